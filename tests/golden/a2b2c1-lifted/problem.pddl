(define (problem kitting-problem)
  (:domain kitting-domain)
  (:objects
    part_gripper tray_gripper - EndEffector
    changing_station_1 - EndEffectorChangingStation
    part_gripper_holder tray_gripper_holder - EndEffectorHolder
    kit_a2b2c1 - Kit
    kit_tray_1 - KitTray
    empty_kit_tray_supply - LargeBoxWithEmptyKitTrays
    finished_kit_receiver - LargeBoxWithKits
    part_a_1 part_b_1 part_c_1 - Part
    part_a_tray part_b_tray part_c_tray - PartsTray
    robot_1 - Robot
    work_table_1 - WorkTable
  )
  (:init
    (endeffector-location-endeffectorholder part_gripper part_gripper_holder)
    (endeffector-location-endeffectorholder tray_gripper tray_gripper_holder)
    (endeffector-type-kit tray_gripper kit_a2b2c1)
    (endeffector-type-kittray tray_gripper kit_tray_1)
    (endeffector-type-part part_gripper part_a_1)
    (endeffector-type-part part_gripper part_b_1)
    (endeffector-type-part part_gripper part_c_1)
    (endeffectorholder-holds-endeffector part_gripper_holder part_gripper)
    (endeffectorholder-holds-endeffector tray_gripper_holder tray_gripper)
    (endeffectorholder-location-changingstation part_gripper_holder changing_station_1)
    (endeffectorholder-location-changingstation tray_gripper_holder changing_station_1)
    (kit-kittray kit_a2b2c1 kit_tray_1)
    (kittray-location-lbwekt kit_tray_1 empty_kit_tray_supply)
    (lbwekt-not-empty empty_kit_tray_supply)
    (lbwk-not-full finished_kit_receiver)
    (origin-part part_a_1 part_a_tray)
    (origin-part part_b_1 part_b_tray)
    (origin-part part_c_1 part_c_tray)
    (part-not-searched)
    (partstray-not-empty part_a_tray)
    (partstray-not-empty part_b_tray)
    (partstray-not-empty part_c_tray)
    (robot-with-no-endeffector robot_1)
    (worktable-empty work_table_1)
    (= (capacity-kit kit_a2b2c1 part_a_tray) 2)
    (= (capacity-kit kit_a2b2c1 part_b_tray) 2)
    (= (capacity-kit kit_a2b2c1 part_c_tray) 1)
    (= (count-found-part-and-part-location-partstray part_a_1 part_a_tray part_a_tray) 0)
    (= (count-found-part-and-part-location-partstray part_b_1 part_b_tray part_b_tray) 0)
    (= (count-found-part-and-part-location-partstray part_c_1 part_c_tray part_c_tray) 0)
    (= (count-found-part-and-part-location-robot-and-robot-holds-part part_a_1 part_a_tray robot_1 robot_1) 0)
    (= (count-found-part-and-part-location-robot-and-robot-holds-part part_b_1 part_b_tray robot_1 robot_1) 0)
    (= (count-found-part-and-part-location-robot-and-robot-holds-part part_c_1 part_c_tray robot_1 robot_1) 0)
    (= (count-part-location-kit part_a_1 kit_a2b2c1) 0)
    (= (count-part-location-kit part_b_1 kit_a2b2c1) 0)
    (= (count-part-location-kit part_c_1 kit_a2b2c1) 0)
    (= (count-part-location-partstray part_a_1 part_a_tray) 4)
    (= (count-part-location-partstray part_b_1 part_b_tray) 4)
    (= (count-part-location-partstray part_c_1 part_c_tray) 4)
    (= (quantity-kit kit_a2b2c1 part_a_tray) 0)
    (= (quantity-kit kit_a2b2c1 part_b_tray) 0)
    (= (quantity-kit kit_a2b2c1 part_c_tray) 0)
    (= (quantity-partstray part_a_tray) 4)
    (= (quantity-partstray part_b_tray) 4)
    (= (quantity-partstray part_c_tray) 4)
  )
  (:goal (and
    (kit-location-lbwk kit_a2b2c1 finished_kit_receiver)
    (= (quantity-kit kit_a2b2c1 part_a_tray) (capacity-kit kit_a2b2c1 part_a_tray))
    (= (quantity-kit kit_a2b2c1 part_b_tray) (capacity-kit kit_a2b2c1 part_b_tray))
    (= (quantity-kit kit_a2b2c1 part_c_tray) (capacity-kit kit_a2b2c1 part_c_tray))))
)
