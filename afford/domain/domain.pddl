; afford: move / pick / drop with AI2-Thor's action semantics, in PDDLStream's style.
; Continuous values (poses, agent configurations, trajectories, hand heights) come from the
; streams in stream.pddl. Collisions with movable objects are derived (UnsafeTraj, UnsafePose)
; from facts certified by the test streams, as in PDDLStream's pick-and-place examples.
; CanMove forbids two moves in a row: one move always suffices between manipulations.
(define (domain afford)
  (:requirements :strips :equality :negative-preconditions :derived-predicates :disjunctive-preconditions)
  (:predicates
    ; static type-like facts
    (Obj ?o) (Graspable ?o) (Region ?r) (Placeable ?o ?r) (Support ?s) (MidAir ?o ?p)
    (Conf ?q) (Pose ?o ?p) (Traj ?t) (Height ?h)
    ; stream-certified facts
    (Motion ?q1 ?t ?q2) (PickConf ?o ?p ?q) (DropConf ?o ?p ?q ?h)
    (Contained ?o ?p ?r) (Resting ?o ?p) (Supports ?s ?ps ?o ?p)
    (CFreeTrajPose ?t ?o ?p) (CFreePosePose ?o ?p ?o2 ?p2)
    ; fluents
    (AtConf ?q) (AtPose ?o ?p) (HandEmpty) (Holding ?o) (CanMove)
    ; derived
    (UnsafeTraj ?t) (UnsafePose ?o ?p) (Supported ?o ?p) (In ?o ?r))

  (:action move
    :parameters (?q1 ?t ?q2)
    :precondition (and (Motion ?q1 ?t ?q2) (AtConf ?q1) (CanMove) (not (UnsafeTraj ?t)))
    :effect (and (AtConf ?q2) (not (AtConf ?q1)) (not (CanMove))))

  (:action pick
    :parameters (?o ?p ?q)
    :precondition (and (Graspable ?o) (PickConf ?o ?p ?q) (AtPose ?o ?p) (AtConf ?q) (HandEmpty))
    :effect (and (Holding ?o) (CanMove) (not (AtPose ?o ?p)) (not (HandEmpty))))

  (:action drop
    :parameters (?o ?p ?q ?h)
    :precondition (and (DropConf ?o ?p ?q ?h) (AtConf ?q) (Holding ?o)
                       (Supported ?o ?p) (not (UnsafePose ?o ?p)))
    :effect (and (AtPose ?o ?p) (HandEmpty) (CanMove) (not (Holding ?o))))

  (:derived (UnsafeTraj ?t)
    (exists (?o2 ?p2) (and (Traj ?t) (AtPose ?o2 ?p2) (not (CFreeTrajPose ?t ?o2 ?p2)))))

  (:derived (UnsafePose ?o ?p)
    (exists (?o2 ?p2) (and (Pose ?o ?p) (AtPose ?o2 ?p2) (not (= ?o ?o2))
                           (not (CFreePosePose ?o ?p ?o2 ?p2)))))

  (:derived (Supported ?o ?p)
    (or (Resting ?o ?p)
        (exists (?s ?ps) (and (Supports ?s ?ps ?o ?p) (AtPose ?s ?ps)))))

  (:derived (In ?o ?r)
    (exists (?p) (and (Contained ?o ?p ?r) (AtPose ?o ?p))))
)
