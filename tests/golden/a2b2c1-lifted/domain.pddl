(define (domain kitting-domain)
  (:requirements :strips :typing :numeric-fluents)
  (:types
    SolidObject - object
    BoxyObject EndEffector EndEffectorChangingStation EndEffectorHolder Kit LargeBoxWithEmptyKitTrays LargeBoxWithKits Robot SkuObject - SolidObject
    WorkTable - BoxyObject
    KitTray Part PartsTray - SkuObject
  )
  (:predicates
    ; The EndEffector rests in the EndEffectorHolder.
    (endeffector-location-endeffectorholder ?endeffector - EndEffector ?endeffectorholder - EndEffectorHolder)
    ; The EndEffector is attached to the Robot.
    (endeffector-location-robot ?endeffector - EndEffector ?robot - Robot)
    ; The EndEffector can grasp the Kit.
    (endeffector-type-kit ?endeffector - EndEffector ?kit - Kit)
    ; The EndEffector can grasp the KitTray.
    (endeffector-type-kittray ?endeffector - EndEffector ?kittray - KitTray)
    ; The EndEffector can grasp the Part.
    (endeffector-type-part ?endeffector - EndEffector ?part - Part)
    ; The EndEffectorHolder holds no end effector.
    (endeffectorholder-empty ?endeffectorholder - EndEffectorHolder)
    ; The EndEffectorHolder holds the EndEffector.
    (endeffectorholder-holds-endeffector ?endeffectorholder - EndEffectorHolder ?endeffector - EndEffector)
    ; The EndEffectorHolder is part of the EndEffectorChangingStation.
    (endeffectorholder-location-changingstation ?endeffectorholder - EndEffectorHolder ?endeffectorchangingstation - EndEffectorChangingStation)
    ; The Kit is built on the KitTray (its design names the tray).
    (kit-kittray ?kit - Kit ?kittray - KitTray)
    ; The Kit is in the LargeBoxWithKits (the finished-kit receiver).
    (kit-location-lbwk ?kit - Kit ?largeboxwithkits - LargeBoxWithKits)
    ; The Kit is held in the Robot's end effector.
    (kit-location-robot ?kit - Kit ?robot - Robot)
    ; The Kit lies on the WorkTable.
    (kit-location-worktable ?kit - Kit ?worktable - WorkTable)
    ; The KitTray is in the LargeBoxWithEmptyKitTrays.
    (kittray-location-lbwekt ?kittray - KitTray ?largeboxwithemptykittrays - LargeBoxWithEmptyKitTrays)
    ; The KitTray is held in the Robot's end effector.
    (kittray-location-robot ?kittray - KitTray ?robot - Robot)
    ; The KitTray lies on the WorkTable.
    (kittray-location-worktable ?kittray - KitTray ?worktable - WorkTable)
    ; The LargeBoxWithEmptyKitTrays still holds kit trays.
    (lbwekt-not-empty ?largeboxwithemptykittrays - LargeBoxWithEmptyKitTrays)
    ; The LargeBoxWithKits has room for another kit.
    (lbwk-not-full ?largeboxwithkits - LargeBoxWithKits)
    ; The WorkTable carries the Kit.
    (on-worktable-kit ?worktable - WorkTable ?kit - Kit)
    ; The WorkTable carries the KitTray.
    (on-worktable-kittray ?worktable - WorkTable ?kittray - KitTray)
    ; The Part comes from the PartsTray (it counts toward that tray's quota in a kit).
    (origin-part ?part - Part ?partstray - PartsTray)
    ; Flag: no part is being sought; orders look-for-part right before take-part.
    (part-not-searched)
    ; The PartsTray still holds parts.
    (partstray-not-empty ?partstray - PartsTray)
    ; The Robot holds nothing in its end effector.
    (robot-empty ?robot - Robot)
    ; The Robot is holding the Kit.
    (robot-holds-kit ?robot - Robot ?kit - Kit)
    ; The Robot is holding the KitTray.
    (robot-holds-kittray ?robot - Robot ?kittray - KitTray)
    ; The Robot is equipped with the EndEffector.
    (robot-with-endeffector ?robot - Robot ?endeffector - EndEffector)
    ; The Robot is equipped with no end effector.
    (robot-with-no-endeffector ?robot - Robot)
    ; Nothing lies on the WorkTable.
    (worktable-empty ?worktable - WorkTable)
  )
  (:functions
    ; Number of parts from the PartsTray that the Kit's design asks for.
    (capacity-kit ?kit - Kit ?partstray - PartsTray)
    ; How many of the token's members hold just: found-part, part-location-partstray.
    (count-found-part-and-part-location-partstray ?part - Part ?partstray1 - PartsTray ?partstray2 - PartsTray)
    ; How many of the token's members hold just: found-part, part-location-robot, robot-holds-part.
    (count-found-part-and-part-location-robot-and-robot-holds-part ?part - Part ?partstray - PartsTray ?robot1 - Robot ?robot2 - Robot)
    ; How many of the token's members hold just: part-location-kit.
    (count-part-location-kit ?part - Part ?kit - Kit)
    ; How many of the token's members hold just: part-location-partstray.
    (count-part-location-partstray ?part - Part ?partstray - PartsTray)
    ; Number of parts from the PartsTray that are in the Kit.
    (quantity-kit ?kit - Kit ?partstray - PartsTray)
    ; Number of parts in the PartsTray.
    (quantity-partstray ?partstray - PartsTray)
  )

  ; The Robot attaches the EndEffector waiting in the EndEffectorHolder.
  (:action attach-eff
    :parameters (?robot - Robot ?endeffector - EndEffector ?endeffectorholder - EndEffectorHolder)
    :precondition (and
      (endeffector-location-endeffectorholder ?endeffector ?endeffectorholder)
      (endeffectorholder-holds-endeffector ?endeffectorholder ?endeffector)
      (robot-with-no-endeffector ?robot))
    :effect (and
      (not (endeffector-location-endeffectorholder ?endeffector ?endeffectorholder))
      (not (endeffectorholder-holds-endeffector ?endeffectorholder ?endeffector))
      (not (robot-with-no-endeffector ?robot))
      (endeffector-location-robot ?endeffector ?robot)
      (endeffectorholder-empty ?endeffectorholder)
      (robot-empty ?robot)
      (robot-with-endeffector ?robot ?endeffector)))

  ; The KitTray on the WorkTable becomes the Kit that is built on it.
  (:action create-kit
    :parameters (?kit - Kit ?kittray - KitTray ?worktable - WorkTable)
    :precondition (and
      (kit-kittray ?kit ?kittray)
      (kittray-location-worktable ?kittray ?worktable)
      (on-worktable-kittray ?worktable ?kittray))
    :effect (and
      (not (on-worktable-kittray ?worktable ?kittray))
      (kit-location-worktable ?kit ?worktable)
      (on-worktable-kit ?worktable ?kit)))

  ; The Robot, with an EndEffector able to grasp it, locates the Part in the PartsTray by sensing.
  (:action look-for-part
    :parameters (?robot - Robot ?part - Part ?partstray - PartsTray ?endeffector - EndEffector)
    :precondition (and
      (endeffector-location-robot ?endeffector ?robot)
      (endeffector-type-part ?endeffector ?part)
      (part-not-searched)
      (partstray-not-empty ?partstray)
      (robot-empty ?robot)
      (robot-with-endeffector ?robot ?endeffector)
      (>= (count-part-location-partstray ?part ?partstray) 1))
    :effect (and
      (not (part-not-searched))
      (increase (count-found-part-and-part-location-partstray ?part ?partstray ?partstray) 1)
      (decrease (count-part-location-partstray ?part ?partstray) 1)))

  ; The Robot puts the Kit it holds into the LargeBoxWithKits.
  (:action put-kit
    :parameters (?robot - Robot ?kit - Kit ?lbwk - LargeBoxWithKits)
    :precondition (and
      (kit-location-robot ?kit ?robot)
      (lbwk-not-full ?lbwk)
      (robot-holds-kit ?robot ?kit))
    :effect (and
      (not (kit-location-robot ?kit ?robot))
      (not (robot-holds-kit ?robot ?kit))
      (kit-location-lbwk ?kit ?lbwk)
      (robot-empty ?robot)))

  ; The Robot puts the KitTray on the WorkTable (seed Figure 2).
  (:action put-kit-tray
    :parameters (?robot - Robot ?kittray - KitTray ?worktable - WorkTable)
    :precondition (and
      (kittray-location-robot ?kittray ?robot)
      (robot-holds-kittray ?robot ?kittray)
      (worktable-empty ?worktable))
    :effect (and
      (not (kittray-location-robot ?kittray ?robot))
      (not (robot-holds-kittray ?robot ?kittray))
      (not (worktable-empty ?worktable))
      (kittray-location-worktable ?kittray ?worktable)
      (on-worktable-kittray ?worktable ?kittray)
      (robot-empty ?robot)))

  ; The Robot puts the Part it holds into the Kit on the WorkTable while the Kit still needs parts from the PartsTray (seed Figure 4).
  (:action put-part
    :parameters (?robot - Robot ?part - Part ?kit - Kit ?worktable - WorkTable ?partstray - PartsTray)
    :precondition (and
      (kit-location-worktable ?kit ?worktable)
      (on-worktable-kit ?worktable ?kit)
      (origin-part ?part ?partstray)
      (>= (count-found-part-and-part-location-robot-and-robot-holds-part ?part ?partstray ?robot ?robot) 1)
      (< (quantity-kit ?kit ?partstray) (capacity-kit ?kit ?partstray)))
    :effect (and
      (part-not-searched)
      (robot-empty ?robot)
      (decrease (count-found-part-and-part-location-robot-and-robot-holds-part ?part ?partstray ?robot ?robot) 1)
      (increase (count-part-location-kit ?part ?kit) 1)
      (increase (quantity-kit ?kit ?partstray) 1)))

  ; The Robot leaves its EndEffector in the empty EndEffectorHolder.
  (:action remove-eff
    :parameters (?robot - Robot ?endeffector - EndEffector ?endeffectorholder - EndEffectorHolder)
    :precondition (and
      (endeffector-location-robot ?endeffector ?robot)
      (endeffectorholder-empty ?endeffectorholder)
      (robot-empty ?robot)
      (robot-with-endeffector ?robot ?endeffector))
    :effect (and
      (not (endeffector-location-robot ?endeffector ?robot))
      (not (endeffectorholder-empty ?endeffectorholder))
      (not (robot-with-endeffector ?robot ?endeffector))
      (endeffector-location-endeffectorholder ?endeffector ?endeffectorholder)
      (endeffectorholder-holds-endeffector ?endeffectorholder ?endeffector)
      (robot-with-no-endeffector ?robot)))

  ; The Robot takes the Kit off the WorkTable with the EndEffector.
  (:action take-kit
    :parameters (?robot - Robot ?kit - Kit ?worktable - WorkTable ?endeffector - EndEffector)
    :precondition (and
      (endeffector-location-robot ?endeffector ?robot)
      (endeffector-type-kit ?endeffector ?kit)
      (kit-location-worktable ?kit ?worktable)
      (on-worktable-kit ?worktable ?kit)
      (robot-empty ?robot)
      (robot-with-endeffector ?robot ?endeffector))
    :effect (and
      (not (kit-location-worktable ?kit ?worktable))
      (not (on-worktable-kit ?worktable ?kit))
      (not (robot-empty ?robot))
      (kit-location-robot ?kit ?robot)
      (robot-holds-kit ?robot ?kit)
      (worktable-empty ?worktable)))

  ; The Robot takes the KitTray out of the LargeBoxWithEmptyKitTrays with the EndEffector, for the empty WorkTable.
  (:action take-kit-tray
    :parameters (?robot - Robot ?kittray - KitTray ?lbwekt - LargeBoxWithEmptyKitTrays ?endeffector - EndEffector ?worktable - WorkTable)
    :precondition (and
      (endeffector-location-robot ?endeffector ?robot)
      (endeffector-type-kittray ?endeffector ?kittray)
      (kittray-location-lbwekt ?kittray ?lbwekt)
      (lbwekt-not-empty ?lbwekt)
      (robot-empty ?robot)
      (robot-with-endeffector ?robot ?endeffector)
      (worktable-empty ?worktable))
    :effect (and
      (not (kittray-location-lbwekt ?kittray ?lbwekt))
      (not (robot-empty ?robot))
      (kittray-location-robot ?kittray ?robot)
      (robot-holds-kittray ?robot ?kittray)))

  ; The Robot takes the located Part out of the PartsTray with the EndEffector, for the Kit on the WorkTable.
  (:action take-part
    :parameters (?robot - Robot ?part - Part ?partstray - PartsTray ?endeffector - EndEffector ?worktable - WorkTable ?kit - Kit)
    :precondition (and
      (endeffector-location-robot ?endeffector ?robot)
      (endeffector-type-part ?endeffector ?part)
      (kit-location-worktable ?kit ?worktable)
      (on-worktable-kit ?worktable ?kit)
      (partstray-not-empty ?partstray)
      (robot-empty ?robot)
      (robot-with-endeffector ?robot ?endeffector)
      (>= (count-found-part-and-part-location-partstray ?part ?partstray ?partstray) 1))
    :effect (and
      (not (robot-empty ?robot))
      (decrease (count-found-part-and-part-location-partstray ?part ?partstray ?partstray) 1)
      (increase (count-found-part-and-part-location-robot-and-robot-holds-part ?part ?partstray ?robot ?robot) 1)
      (decrease (quantity-partstray ?partstray) 1)))
)
