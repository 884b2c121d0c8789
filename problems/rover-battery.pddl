; The rover starts at w0 with its battery between 50% and 75%; the rock sample is at w1.
(define (problem rover-battery-1)
  (:domain rover-battery)
  (:objects rover0 - rover  store0 - store  lander0 - lander  w0 w1 base - waypoint)
  (:init
    (at rover0 w0) (at_lander lander0 base) (store_of store0 rover0) (empty_store store0)
    (battery_level_above_25_perc rover0) (battery_level_above_50_perc rover0)
    (can_traverse rover0 w0 w1) (can_traverse rover0 w1 w0)
    (can_traverse rover0 w0 base) (can_traverse rover0 base w0)
    (can_traverse rover0 base w1) (can_traverse rover0 w1 base)
    (at_rock_sample w1))
  (:goal (communicated_rock_data w1)))
