; The valid problem for base-domain.pddl.
(define (problem mini-rover-1)
  (:domain mini-rover)
  (:objects
    r1 - rover
    hill crater - waypoint
    s1 - sample)
  (:init
    (at r1 base)
    (empty r1)
    (sample-at s1 crater)
    (linked base hill) (linked hill base)
    (linked hill crater) (linked crater hill)
    (= (distance base hill) 2) (= (distance hill base) 2)
    (= (distance hill crater) 3) (= (distance crater hill) 3)
    (= (total-cost) 0))
  (:goal (and (stored s1) (at r1 base) (not (holding r1 s1))))
  (:metric minimize (total-cost)))
