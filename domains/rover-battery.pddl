; The HELM paper's Example 1: an IPC-style rover that also tracks its battery level.
; Rock sampling needs the battery above 75%, and only a reset at the lander recharges it.
(define (domain rover-battery)
  (:requirements :strips :typing)
  (:types rover waypoint store lander)
  (:predicates
    (at ?r - rover ?w - waypoint)
    (at_lander ?l - lander ?w - waypoint)
    (can_traverse ?r - rover ?x - waypoint ?y - waypoint)
    (battery_level_above_25_perc ?r - rover)
    (battery_level_above_50_perc ?r - rover)
    (battery_level_above_75_perc ?r - rover)
    (store_of ?s - store ?r - rover)
    (empty_store ?s - store)
    (full_store ?s - store)
    (at_rock_sample ?w - waypoint)
    (have_rock_analysis ?r - rover ?w - waypoint)
    (communicated_rock_data ?w - waypoint))

  (:action navigate
    :parameters (?r - rover ?x - waypoint ?y - waypoint)
    :precondition (and (at ?r ?x) (can_traverse ?r ?x ?y) (battery_level_above_25_perc ?r))
    :effect (and (not (at ?r ?x)) (at ?r ?y)))

  (:action reset_at_lander
    :parameters (?r - rover ?l - lander ?w - waypoint)
    :precondition (and (at ?r ?w) (at_lander ?l ?w))
    :effect (and (battery_level_above_25_perc ?r) (battery_level_above_50_perc ?r)
                 (battery_level_above_75_perc ?r)))

  (:action sample_rock
    :parameters (?r - rover ?s - store ?w - waypoint)
    :precondition (and (at ?r ?w) (at_rock_sample ?w) (store_of ?s ?r) (empty_store ?s)
                       (battery_level_above_75_perc ?r))
    :effect (and (not (empty_store ?s)) (full_store ?s) (have_rock_analysis ?r ?w)
                 (not (at_rock_sample ?w)) (not (battery_level_above_75_perc ?r))))

  (:action drop
    :parameters (?r - rover ?s - store)
    :precondition (and (store_of ?s ?r) (full_store ?s))
    :effect (and (not (full_store ?s)) (empty_store ?s)))

  (:action communicate_rock_data
    :parameters (?r - rover ?l - lander ?p - waypoint ?x - waypoint ?y - waypoint)
    :precondition (and (at ?r ?x) (at_lander ?l ?y) (have_rock_analysis ?r ?p)
                       (battery_level_above_50_perc ?r))
    :effect (communicated_rock_data ?p)))
