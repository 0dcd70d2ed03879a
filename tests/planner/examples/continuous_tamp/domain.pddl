; afford's own port of the shape of PDDLStream's examples/continuous_tamp: blocks on a 1-D
; table with regions, a gripper whose moves cost their distance, and a place precondition that
; is a forall/imply over the other blocks' poses.
(define (domain continuous-tamp)
  (:requirements :strips :equality :derived-predicates :action-costs)
  (:predicates (Block ?b) (Region ?r) (Pose ?b ?p) (Conf ?q) (Traj ?t) (Contained ?b ?p ?r)
    (Kin ?b ?q ?p) (Motion ?q1 ?t ?q2) (CFree ?b1 ?p1 ?b2 ?p2)
    (AtPose ?b ?p) (AtConf ?q) (Holding ?b) (HandEmpty) (CanMove) (In ?b ?r))
  (:functions (Distance ?q1 ?q2))
  (:action move
    :parameters (?q1 ?t ?q2)
    :precondition (and (Motion ?q1 ?t ?q2) (AtConf ?q1) (CanMove))
    :effect (and (AtConf ?q2) (not (AtConf ?q1)) (not (CanMove)) (increase (total-cost) (Distance ?q1 ?q2))))
  (:action pick
    :parameters (?b ?p ?q)
    :precondition (and (Kin ?b ?q ?p) (AtConf ?q) (AtPose ?b ?p) (HandEmpty))
    :effect (and (Holding ?b) (CanMove) (not (AtPose ?b ?p)) (not (HandEmpty)) (increase (total-cost) 10)))
  (:action place
    :parameters (?b ?p ?q)
    :precondition (and (Kin ?b ?q ?p) (AtConf ?q) (Holding ?b)
                       (forall (?b2 ?p2) (imply (AtPose ?b2 ?p2) (CFree ?b ?p ?b2 ?p2))))
    :effect (and (AtPose ?b ?p) (HandEmpty) (CanMove) (not (Holding ?b)) (increase (total-cost) 10)))
  (:derived (In ?b ?r) (exists (?p) (and (Contained ?b ?p ?r) (AtPose ?b ?p)))))
