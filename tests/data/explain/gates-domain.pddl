; Two minimal ways to refute the foil <open-a, open-b>: reveal r, or reveal both s and t.
; Model updates: r 5 (set-r add, clear-r pre and delete, open-a and open-b pre), s 2, t 2.
; So under the updates cost model {s, t} (4) beats {r} (5); under unit costs {r} (size 1) wins.
(define (domain gates)
  (:requirements :strips)
  (:predicates
    (r)
    (s)
    (t)
    (g)
    (ready))
  (:action set-r
    :parameters ()
    :precondition (ready)
    :effect (r))
  (:action clear-r
    :parameters ()
    :precondition (r)
    :effect (not (r)))
  (:action prepare
    :parameters ()
    :precondition (ready)
    :effect (and (s) (t)))
  (:action open-a
    :parameters ()
    :precondition (and (r) (s))
    :effect (g))
  (:action open-b
    :parameters ()
    :precondition (and (r) (t))
    :effect (g)))
