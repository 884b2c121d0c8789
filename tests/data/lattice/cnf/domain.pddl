; A CNF formula as a plan (tests/test_abstract_semantics.py).
; (choose ?v) is uncertain once h is dropped: applied or not, it sets variable v.
; (sat-pos ?v ?k) / (sat-neg ?v ?k) add the clause atom (c ?k) when v has the polarity that
; literal (v, k) needs. With the goal asking every clause atom, the plan is valid in M_{h}
; exactly when the formula is satisfiable.
(define (domain cnf)
  (:requirements :strips :negative-preconditions)
  (:predicates (h) (x ?v) (c ?k) (pos ?v ?k) (neg ?v ?k))
  (:action choose
    :parameters (?v)
    :precondition (h)
    :effect (x ?v))
  (:action sat-pos
    :parameters (?v ?k)
    :precondition (and (x ?v) (pos ?v ?k))
    :effect (c ?k))
  (:action sat-neg
    :parameters (?v ?k)
    :precondition (and (not (x ?v)) (neg ?v ?k))
    :effect (c ?k)))
