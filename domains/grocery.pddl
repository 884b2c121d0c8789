; Grocery put-away: the HELM paper's robot demonstration (Sreedharan, Srivastava & Kambhampati,
; IJCAI 2018, section "Robot Demonstration"), written small for helm-cli.
;
; A robot arm puts three items from the table away: the tablets into the medicine cabinet, the
; energy drink into the fridge and the sugar jar onto the high pantry shelf. As in the paper's most
; concrete model, pick-up and place take geometric arguments: a pose (the grasp: where the gripper
; holds the item) and a trajectory (the arm's motion). The poses are already symbols for regions of
; the item (top, bottom, lid), and the motion planner's answers are static facts: which grasp can
; lift an item (is_pickup_pose), from which grasp it can be set down where it belongs
; (is_putdown_pose), and which motions are free of collisions (is_collision_free_traj).
; When the robot cannot put an item away itself, it hands it to the human, at a higher cost.
(define (domain grocery)
  (:requirements :strips :typing :action-costs)
  (:types item storage pose traj)
  (:predicates
    ; the task
    (in ?x - item ?y - storage)
    (holding ?x - item ?u - pose)                ; the gripper holds ?x at grasp ?u
    (handempty)
    (item_putaway ?x - item)
    (is_condiment_type ?x - item)
    (is_medicine_type ?x - item)
    (is_drink_type ?x - item)
    (is_high_shelf ?y - storage)
    (is_medicine_cabinet ?y - storage)
    (is_fridge ?y - storage)
    ; the geometry, as the motion planner found it
    (is_pickup_pose ?u - pose ?x - item)         ; grasp ?u can lift ?x
    (is_putdown_pose ?u - pose ?x - item)        ; held at ?u, ?x can be set down where it belongs
    (is_collision_free_traj ?x - item ?y - storage ?u - pose ?v - traj)) ; moving ?x held at ?u
                                                 ; along ?v, to or from ?y, hits nothing
  (:functions (total-cost) - number)

  (:action pickup
    :parameters (?x - item ?y - storage ?u - pose ?v - traj)
    :precondition (and (is_pickup_pose ?u ?x) (is_collision_free_traj ?x ?y ?u ?v)
                       (in ?x ?y) (handempty))
    :effect (and (not (handempty)) (not (in ?x ?y)) (holding ?x ?u)
                 (increase (total-cost) 1)))

  (:action place_in_high_shelf
    :parameters (?x - item ?y - storage ?u - pose ?v - traj)
    :precondition (and (is_putdown_pose ?u ?x) (is_collision_free_traj ?x ?y ?u ?v)
                       (is_condiment_type ?x) (holding ?x ?u) (is_high_shelf ?y))
    :effect (and (handempty) (in ?x ?y) (not (holding ?x ?u)) (item_putaway ?x)
                 (increase (total-cost) 1)))

  (:action place_in_cabinet
    :parameters (?x - item ?y - storage ?u - pose ?v - traj)
    :precondition (and (is_putdown_pose ?u ?x) (is_collision_free_traj ?x ?y ?u ?v)
                       (is_medicine_type ?x) (holding ?x ?u) (is_medicine_cabinet ?y))
    :effect (and (handempty) (in ?x ?y) (not (holding ?x ?u)) (item_putaway ?x)
                 (increase (total-cost) 1)))

  (:action place_in_fridge
    :parameters (?x - item ?y - storage ?u - pose ?v - traj)
    :precondition (and (is_putdown_pose ?u ?x) (is_collision_free_traj ?x ?y ?u ?v)
                       (is_drink_type ?x) (holding ?x ?u) (is_fridge ?y))
    :effect (and (handempty) (in ?x ?y) (not (holding ?x ?u)) (item_putaway ?x)
                 (increase (total-cost) 1)))

  ; the human takes the item from the gripper and puts it away; asking for help costs more
  (:action handover
    :parameters (?x - item ?u - pose)
    :precondition (holding ?x ?u)
    :effect (and (handempty) (not (holding ?x ?u)) (item_putaway ?x)
                 (increase (total-cost) 5))))
