(define (stream continuous-tamp)
  (:function (Distance ?q1 ?q2) (and (Conf ?q1) (Conf ?q2)))
  (:stream sample-pose
    :inputs (?b ?r) :domain (and (Block ?b) (Region ?r))
    :outputs (?p) :certified (and (Pose ?b ?p) (Contained ?b ?p ?r)))
  (:stream inverse-kinematics
    :inputs (?b ?p) :domain (Pose ?b ?p)
    :outputs (?q) :certified (and (Conf ?q) (Kin ?b ?q ?p)))
  (:stream plan-motion
    :inputs (?q1 ?q2) :domain (and (Conf ?q1) (Conf ?q2))
    :outputs (?t) :certified (and (Traj ?t) (Motion ?q1 ?t ?q2)))
  (:stream test-cfree
    :inputs (?b1 ?p1 ?b2 ?p2) :domain (and (Pose ?b1 ?p1) (Pose ?b2 ?p2))
    :certified (CFree ?b1 ?p1 ?b2 ?p2))
  (:stream test-region
    :inputs (?b ?p ?r) :domain (and (Pose ?b ?p) (Region ?r))
    :certified (Contained ?b ?p ?r)))
