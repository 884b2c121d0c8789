; An ill-typed argument inside a conditional effect's condition.
(define (domain mini-rover)
  (:requirements :strips :typing :negative-preconditions :equality :action-costs)
  (:types rover waypoint sample - object)
  (:constants base - waypoint)
  (:predicates
    (at ?r - rover ?w - waypoint)
    (linked ?from ?to - waypoint)
    (sample-at ?s - sample ?w - waypoint)
    (holding ?r - rover ?s - sample)
    (empty ?r - rover)
    (stored ?s - sample))
  (:functions
    (total-cost) - number
    (distance ?from ?to - waypoint) - number)

  (:action move
    :parameters (?r - rover ?from ?to - waypoint)
    :precondition (and (at ?r ?from) (linked ?from ?to) (not (= ?from ?to)))
    :effect (and (not (at ?r ?from)) (at ?r ?to)
                 (increase (total-cost) (distance ?from ?to))))

  (:action pick
    :parameters (?r - rover ?s - sample ?w - waypoint)
    :precondition (and (at ?r ?w) (sample-at ?s ?w) (empty ?r))
    :effect (and (not (sample-at ?s ?w)) (not (empty ?r)) (holding ?r ?s)
                 (increase (total-cost) 1)))

  (:action drop
    :parameters (?r - rover ?s - sample)
    :precondition (and (at ?r base) (holding ?r ?s) (not (stored ?s)))
    :effect (and (not (holding ?r ?s)) (empty ?r) (stored ?s) (when (at ?s base) (empty ?r))
                 (increase (total-cost) 1))))
