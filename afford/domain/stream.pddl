; afford's streams. The two affordance streams (sample-pickable-position,
; sample-droppable-position) are where the hand-designed and learned methods differ; every
; other stream is geometry shared by both.
(define (stream afford)
  (:stream sample-pose-in-region
    :inputs (?o ?r)
    :domain (Placeable ?o ?r)
    :outputs (?p)
    :certified (and (Pose ?o ?p) (Contained ?o ?p ?r) (Resting ?o ?p)))

  (:stream sample-support-pose
    :inputs (?s ?o ?p)
    :domain (and (Support ?s) (MidAir ?o ?p))
    :outputs (?ps)
    :certified (and (Pose ?s ?ps) (Supports ?s ?ps ?o ?p) (Resting ?s ?ps)))

  (:stream sample-pickable-position
    :inputs (?o ?p)
    :domain (and (Graspable ?o) (Pose ?o ?p))
    :outputs (?q)
    :certified (and (Conf ?q) (PickConf ?o ?p ?q)))

  (:stream sample-droppable-position
    :inputs (?o ?p)
    :domain (and (Graspable ?o) (Pose ?o ?p))
    :outputs (?q ?h)
    :certified (and (Conf ?q) (Height ?h) (DropConf ?o ?p ?q ?h)))

  (:stream plan-motion
    :inputs (?q1 ?q2)
    :domain (and (Conf ?q1) (Conf ?q2))
    :fluents (AtPose)
    :outputs (?t)
    :certified (and (Traj ?t) (Motion ?q1 ?t ?q2)))

  (:stream test-cfree-traj-pose
    :inputs (?t ?o ?p)
    :domain (and (Traj ?t) (Pose ?o ?p))
    :certified (CFreeTrajPose ?t ?o ?p))

  ; Cabinets (afford/domain/cabinets.py): "agent positions for opening and closing an object".
  (:stream sample-openable-position
    :inputs (?c)
    :domain (Openable ?c)
    :outputs (?q)
    :certified (and (Conf ?q) (OpenConf ?c ?q)))

  (:stream sample-closable-position
    :inputs (?c)
    :domain (Openable ?c)
    :outputs (?q)
    :certified (and (Conf ?q) (CloseConf ?c ?q)))

  (:stream sample-reach-in-position
    :inputs (?o ?p ?c)
    :domain (InsideAt ?o ?p ?c)
    :outputs (?q)
    :certified (and (Conf ?q) (ReachConf ?o ?p ?c ?q)))

  (:stream test-cfree-traj-door
    :inputs (?t ?c)
    :domain (and (Traj ?t) (Openable ?c))
    :certified (CFreeTrajDoor ?t ?c))

  (:stream test-cfree-pose-pose
    :inputs (?o ?p ?o2 ?p2)
    :domain (and (Pose ?o ?p) (Pose ?o2 ?p2))
    :certified (CFreePosePose ?o ?p ?o2 ?p2))
)
