; Three items on the table. The sugar jar has no grasp that works all the way onto the high shelf,
; so no collision-free way exists for the robot to place it there itself:
;   top grasp:    lifts it, but the shelf above leaves no room for the hand to set the jar down
;   bottom grasp: could set it down, but reaching under the jar collides with the table
;   lid grasp:    the jar would hang low enough, but the lid cannot bear the jar's weight
(define (problem grocery-putaway)
  (:domain grocery)
  (:objects
    tablets energy_drink sugar - item
    table medicine_cabinet fridge high_shelf - storage
    tablets_top drink_side sugar_top sugar_bottom sugar_lid - pose
    lift_tablets into_cabinet lift_drink into_fridge
    lift_sugar_top lift_sugar_bottom lift_sugar_lid
    shelf_from_top shelf_from_bottom shelf_from_lid - traj)
  (:init
    (handempty)
    (in tablets table) (in energy_drink table) (in sugar table)
    (is_medicine_type tablets) (is_drink_type energy_drink) (is_condiment_type sugar)
    (is_medicine_cabinet medicine_cabinet) (is_fridge fridge) (is_high_shelf high_shelf)
    ; the tablets: from the top, into the cabinet
    (is_pickup_pose tablets_top tablets) (is_putdown_pose tablets_top tablets)
    (is_collision_free_traj tablets table tablets_top lift_tablets)
    (is_collision_free_traj tablets medicine_cabinet tablets_top into_cabinet)
    ; the energy drink: from the side, into the fridge
    (is_pickup_pose drink_side energy_drink) (is_putdown_pose drink_side energy_drink)
    (is_collision_free_traj energy_drink table drink_side lift_drink)
    (is_collision_free_traj energy_drink fridge drink_side into_fridge)
    ; the sugar jar, top grasp: no put-down pose on the high shelf
    (is_pickup_pose sugar_top sugar)
    (is_collision_free_traj sugar table sugar_top lift_sugar_top)
    (is_collision_free_traj sugar high_shelf sugar_top shelf_from_top)
    ; bottom grasp: lift_sugar_bottom is not collision-free (the gripper hits the table)
    (is_pickup_pose sugar_bottom sugar) (is_putdown_pose sugar_bottom sugar)
    (is_collision_free_traj sugar high_shelf sugar_bottom shelf_from_bottom)
    ; lid grasp: not a pick-up pose
    (is_putdown_pose sugar_lid sugar)
    (is_collision_free_traj sugar table sugar_lid lift_sugar_lid)
    (is_collision_free_traj sugar high_shelf sugar_lid shelf_from_lid)
    (= (total-cost) 0))
  (:goal (and (item_putaway tablets) (item_putaway energy_drink) (item_putaway sugar)))
  (:metric minimize (total-cost)))
