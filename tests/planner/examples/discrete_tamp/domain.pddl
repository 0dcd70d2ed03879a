; afford's own port of the shape of PDDLStream's examples/discrete_tamp: blocks on a row of
; cells, a gripper that moves between configurations at a cost equal to the distance.
(define (domain discrete-tamp)
  (:requirements :strips :equality :derived-predicates :action-costs)
  (:predicates (Conf ?q) (Block ?b) (Pose ?p) (Kin ?q ?p) (AtPose ?b ?p) (AtConf ?q)
               (Holding ?b) (HandEmpty) (CFree ?p1 ?p2) (Unsafe ?p))
  (:functions (Distance ?q1 ?q2))
  (:action move
    :parameters (?q1 ?q2)
    :precondition (and (Conf ?q1) (Conf ?q2) (AtConf ?q1))
    :effect (and (AtConf ?q2) (not (AtConf ?q1)) (increase (total-cost) (Distance ?q1 ?q2))))
  (:action pick
    :parameters (?b ?p ?q)
    :precondition (and (Block ?b) (Kin ?q ?p) (AtConf ?q) (AtPose ?b ?p) (HandEmpty))
    :effect (and (Holding ?b) (not (AtPose ?b ?p)) (not (HandEmpty)) (increase (total-cost) 1)))
  (:action place
    :parameters (?b ?p ?q)
    :precondition (and (Block ?b) (Kin ?q ?p) (AtConf ?q) (Holding ?b) (not (Unsafe ?p)))
    :effect (and (AtPose ?b ?p) (HandEmpty) (not (Holding ?b)) (increase (total-cost) 1)))
  (:derived (Unsafe ?p)
    (exists (?b2 ?p2) (and (Pose ?p) (AtPose ?b2 ?p2) (not (CFree ?p ?p2))))))
