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
    (UnsafeTraj ?t) (UnsafePose ?o ?p) (Supported ?o ?p) (In ?o ?r)
    ; cabinets (tasks 4 and 5): static, stream-certified, fluents, derived
    (Openable ?c) (InsideAt ?o ?p ?c)
    (OpenConf ?c ?q) (CloseConf ?c ?q) (ReachConf ?o ?p ?c ?q) (CFreeTrajDoor ?t ?c)
    (IsOpen ?c) (IsClosed ?c)
    (Enclosed ?o) (DoorInTheWay ?t))

  (:action move
    :parameters (?q1 ?t ?q2)
    :precondition (and (Motion ?q1 ?t ?q2) (AtConf ?q1) (CanMove) (not (UnsafeTraj ?t))
                       (not (DoorInTheWay ?t)))
    :effect (and (AtConf ?q2) (not (AtConf ?q1)) (not (CanMove))))

  (:action pick
    :parameters (?o ?p ?q)
    :precondition (and (Graspable ?o) (PickConf ?o ?p ?q) (AtPose ?o ?p) (AtConf ?q) (HandEmpty)
                       (not (Enclosed ?o)))
    :effect (and (Holding ?o) (CanMove) (not (AtPose ?o ?p)) (not (HandEmpty))))

  (:action drop
    :parameters (?o ?p ?q ?h)
    :precondition (and (DropConf ?o ?p ?q ?h) (AtConf ?q) (Holding ?o)
                       (Supported ?o ?p) (not (UnsafePose ?o ?p)))
    :effect (and (AtPose ?o ?p) (HandEmpty) (CanMove) (not (Holding ?o))))

  ; OpenObject / CloseObject (AI2-Thor): from a position where the handle is visible and the
  ; swinging door misses the agent. Like pick and drop, each is a manipulation: a move may follow.
  (:action open
    :parameters (?c ?q)
    :precondition (and (Openable ?c) (OpenConf ?c ?q) (AtConf ?q) (IsClosed ?c))
    :effect (and (IsOpen ?c) (CanMove) (not (IsClosed ?c))))

  (:action close
    :parameters (?c ?q)
    :precondition (and (Openable ?c) (CloseConf ?c ?q) (AtConf ?q) (IsOpen ?c))
    :effect (and (IsClosed ?c) (CanMove) (not (IsOpen ?c))))

  ; PickupObject of an object inside a cabinet: only through the open door, from in front of it.
  (:action pick-inside
    :parameters (?o ?p ?c ?q)
    :precondition (and (Graspable ?o) (InsideAt ?o ?p ?c) (ReachConf ?o ?p ?c ?q) (IsOpen ?c)
                       (AtPose ?o ?p) (AtConf ?q) (HandEmpty))
    :effect (and (Holding ?o) (CanMove) (not (AtPose ?o ?p)) (not (HandEmpty))))

  (:derived (Enclosed ?o)
    (exists (?p ?c) (and (InsideAt ?o ?p ?c) (AtPose ?o ?p))))

  (:derived (DoorInTheWay ?t)
    (exists (?c) (and (Traj ?t) (IsOpen ?c) (not (CFreeTrajDoor ?t ?c)))))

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
