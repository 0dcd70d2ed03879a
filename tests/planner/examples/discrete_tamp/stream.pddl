(define (stream discrete-tamp)
  (:function (Distance ?q1 ?q2) (and (Conf ?q1) (Conf ?q2)))
  (:stream sample-pose
    :outputs (?p)
    :certified (Pose ?p))
  (:stream inverse-kinematics
    :inputs (?p)
    :domain (Pose ?p)
    :outputs (?q)
    :certified (and (Kin ?q ?p) (Conf ?q)))
  (:stream test-cfree
    :inputs (?p1 ?p2)
    :domain (and (Pose ?p1) (Pose ?p2))
    :certified (CFree ?p1 ?p2)))
