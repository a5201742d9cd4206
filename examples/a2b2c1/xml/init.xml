<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by kitcomp convert from init.owl. xsi:nil marks a value the
     Kitting ontology requires but the OWL file leaves unknown. -->
<s:KittingInit xmlns:s="https://kitcomp.org/schemas/soap" xmlns:k="https://kitcomp.org/schemas/kitting" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xml:base="https://kitcomp.org/examples/a2b2c1">
  <Name>kitting-problem</Name>
  <Object xsi:type="k:EndEffectorChangingStationType">
    <Name>changing_station_1</Name>
    <PrimaryLocation xsi:nil="true"/>
    <BaseName xsi:nil="true"/>
    <EndEffectorHolderName>part_gripper_holder</EndEffectorHolderName>
    <EndEffectorHolderName>tray_gripper_holder</EndEffectorHolderName>
  </Object>
  <Object xsi:type="k:LargeBoxWithEmptyKitTraysType">
    <Name>empty_kit_tray_supply</Name>
    <PrimaryLocation xsi:nil="true"/>
    <LargeContainerName xsi:nil="true"/>
    <KitTrayName>kit_tray_1</KitTrayName>
  </Object>
  <Object xsi:type="k:LargeBoxWithKitsType">
    <Name>finished_kit_receiver</Name>
    <PrimaryLocation xsi:nil="true"/>
    <LargeContainerName xsi:nil="true"/>
    <KitDesignName xsi:nil="true"/>
    <Capacity xsi:nil="true"/>
  </Object>
  <Object xsi:type="k:KitType">
    <Name>kit_a2b2c1</Name>
    <PrimaryLocation xsi:nil="true"/>
    <TrayName>kit_tray_1</TrayName>
    <DesignName>kit_design_a2b2c1</DesignName>
  </Object>
  <Object xsi:type="k:KitTrayType">
    <Name>kit_tray_1</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName>sku_kit_tray</SkuName>
  </Object>
  <Object xsi:type="k:PartType">
    <Name>part_a_1</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName>sku_part_a</SkuName>
  </Object>
  <Object xsi:type="k:PartType">
    <Name>part_a_2</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName>sku_part_a</SkuName>
  </Object>
  <Object xsi:type="k:PartType">
    <Name>part_a_3</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName>sku_part_a</SkuName>
  </Object>
  <Object xsi:type="k:PartType">
    <Name>part_a_4</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName>sku_part_a</SkuName>
  </Object>
  <Object xsi:type="k:PartsTrayType">
    <Name>part_a_tray</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName xsi:nil="true"/>
  </Object>
  <Object xsi:type="k:PartType">
    <Name>part_b_1</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName>sku_part_b</SkuName>
  </Object>
  <Object xsi:type="k:PartType">
    <Name>part_b_2</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName>sku_part_b</SkuName>
  </Object>
  <Object xsi:type="k:PartType">
    <Name>part_b_3</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName>sku_part_b</SkuName>
  </Object>
  <Object xsi:type="k:PartType">
    <Name>part_b_4</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName>sku_part_b</SkuName>
  </Object>
  <Object xsi:type="k:PartsTrayType">
    <Name>part_b_tray</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName xsi:nil="true"/>
  </Object>
  <Object xsi:type="k:PartType">
    <Name>part_c_1</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName>sku_part_c</SkuName>
  </Object>
  <Object xsi:type="k:PartType">
    <Name>part_c_2</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName>sku_part_c</SkuName>
  </Object>
  <Object xsi:type="k:PartType">
    <Name>part_c_3</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName>sku_part_c</SkuName>
  </Object>
  <Object xsi:type="k:PartType">
    <Name>part_c_4</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName>sku_part_c</SkuName>
  </Object>
  <Object xsi:type="k:PartsTrayType">
    <Name>part_c_tray</Name>
    <PrimaryLocation xsi:nil="true"/>
    <SkuName xsi:nil="true"/>
  </Object>
  <Object xsi:type="k:VacuumEffectorSingleCupType">
    <Name>part_gripper</Name>
    <PrimaryLocation xsi:nil="true"/>
    <Weight xsi:nil="true"/>
    <MaximumLoadWeight xsi:nil="true"/>
    <CupDiameter xsi:nil="true"/>
    <Length xsi:nil="true"/>
  </Object>
  <Object xsi:type="k:EndEffectorHolderType">
    <Name>part_gripper_holder</Name>
    <PrimaryLocation xsi:nil="true"/>
    <EndEffectorName>part_gripper</EndEffectorName>
  </Object>
  <!-- The kitting robot. -->
  <Object xsi:type="k:RobotType">
    <Name>robot_1</Name>
    <PrimaryLocation xsi:nil="true"/>
    <MaximumLoadWeight xsi:nil="true"/>
  </Object>
  <Object xsi:type="k:VacuumEffectorMultiCupType">
    <Name>tray_gripper</Name>
    <PrimaryLocation xsi:nil="true"/>
    <Weight xsi:nil="true"/>
    <MaximumLoadWeight xsi:nil="true"/>
    <CupDiameter xsi:nil="true"/>
    <Length xsi:nil="true"/>
    <ArrayNumber xsi:nil="true"/>
    <ArrayRadius xsi:nil="true"/>
  </Object>
  <Object xsi:type="k:EndEffectorHolderType">
    <Name>tray_gripper_holder</Name>
    <PrimaryLocation xsi:nil="true"/>
    <EndEffectorName>tray_gripper</EndEffectorName>
  </Object>
  <!-- Where kits are built. -->
  <Object xsi:type="k:WorkTableType">
    <Name>work_table_1</Name>
    <PrimaryLocation xsi:nil="true"/>
    <Length xsi:nil="true"/>
    <Width xsi:nil="true"/>
    <Height xsi:nil="true"/>
  </Object>
  <DataThing xsi:type="k:KitDesignType">
    <Name>kit_design_a2b2c1</Name>
    <KitTraySkuName>sku_kit_tray</KitTraySkuName>
    <PartRefAndPose xsi:nil="true"/>
  </DataThing>
  <DataThing xsi:type="k:StockKeepingUnitType">
    <Name>sku_kit_tray</Name>
    <Shape xsi:nil="true"/>
    <Weight xsi:nil="true"/>
  </DataThing>
  <DataThing xsi:type="k:StockKeepingUnitType">
    <Name>sku_part_a</Name>
    <Shape xsi:nil="true"/>
    <Weight xsi:nil="true"/>
  </DataThing>
  <DataThing xsi:type="k:StockKeepingUnitType">
    <Name>sku_part_b</Name>
    <Shape xsi:nil="true"/>
    <Weight xsi:nil="true"/>
  </DataThing>
  <DataThing xsi:type="k:StockKeepingUnitType">
    <Name>sku_part_c</Name>
    <Shape xsi:nil="true"/>
    <Weight xsi:nil="true"/>
  </DataThing>
  <Predicate>
    <Name>init.endeffector-location-endeffectorholder.part_gripper.part_gripper_holder</Name>
    <Kind>endeffector-location-endeffectorholder</Kind>
    <TargetParameterName>part_gripper</TargetParameterName>
    <ReferenceParameterName>part_gripper_holder</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffector-location-endeffectorholder.tray_gripper.tray_gripper_holder</Name>
    <Kind>endeffector-location-endeffectorholder</Kind>
    <TargetParameterName>tray_gripper</TargetParameterName>
    <ReferenceParameterName>tray_gripper_holder</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffector-type-kit.tray_gripper.kit_a2b2c1</Name>
    <Kind>endeffector-type-kit</Kind>
    <TargetParameterName>tray_gripper</TargetParameterName>
    <ReferenceParameterName>kit_a2b2c1</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffector-type-kittray.tray_gripper.kit_tray_1</Name>
    <Kind>endeffector-type-kittray</Kind>
    <TargetParameterName>tray_gripper</TargetParameterName>
    <ReferenceParameterName>kit_tray_1</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffector-type-part.part_gripper.part_a_1</Name>
    <Kind>endeffector-type-part</Kind>
    <TargetParameterName>part_gripper</TargetParameterName>
    <ReferenceParameterName>part_a_1</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffector-type-part.part_gripper.part_a_2</Name>
    <Kind>endeffector-type-part</Kind>
    <TargetParameterName>part_gripper</TargetParameterName>
    <ReferenceParameterName>part_a_2</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffector-type-part.part_gripper.part_a_3</Name>
    <Kind>endeffector-type-part</Kind>
    <TargetParameterName>part_gripper</TargetParameterName>
    <ReferenceParameterName>part_a_3</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffector-type-part.part_gripper.part_a_4</Name>
    <Kind>endeffector-type-part</Kind>
    <TargetParameterName>part_gripper</TargetParameterName>
    <ReferenceParameterName>part_a_4</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffector-type-part.part_gripper.part_b_1</Name>
    <Kind>endeffector-type-part</Kind>
    <TargetParameterName>part_gripper</TargetParameterName>
    <ReferenceParameterName>part_b_1</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffector-type-part.part_gripper.part_b_2</Name>
    <Kind>endeffector-type-part</Kind>
    <TargetParameterName>part_gripper</TargetParameterName>
    <ReferenceParameterName>part_b_2</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffector-type-part.part_gripper.part_b_3</Name>
    <Kind>endeffector-type-part</Kind>
    <TargetParameterName>part_gripper</TargetParameterName>
    <ReferenceParameterName>part_b_3</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffector-type-part.part_gripper.part_b_4</Name>
    <Kind>endeffector-type-part</Kind>
    <TargetParameterName>part_gripper</TargetParameterName>
    <ReferenceParameterName>part_b_4</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffector-type-part.part_gripper.part_c_1</Name>
    <Kind>endeffector-type-part</Kind>
    <TargetParameterName>part_gripper</TargetParameterName>
    <ReferenceParameterName>part_c_1</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffector-type-part.part_gripper.part_c_2</Name>
    <Kind>endeffector-type-part</Kind>
    <TargetParameterName>part_gripper</TargetParameterName>
    <ReferenceParameterName>part_c_2</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffector-type-part.part_gripper.part_c_3</Name>
    <Kind>endeffector-type-part</Kind>
    <TargetParameterName>part_gripper</TargetParameterName>
    <ReferenceParameterName>part_c_3</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffector-type-part.part_gripper.part_c_4</Name>
    <Kind>endeffector-type-part</Kind>
    <TargetParameterName>part_gripper</TargetParameterName>
    <ReferenceParameterName>part_c_4</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffectorholder-holds-endeffector.part_gripper_holder.part_gripper</Name>
    <Kind>endeffectorholder-holds-endeffector</Kind>
    <TargetParameterName>part_gripper_holder</TargetParameterName>
    <ReferenceParameterName>part_gripper</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffectorholder-holds-endeffector.tray_gripper_holder.tray_gripper</Name>
    <Kind>endeffectorholder-holds-endeffector</Kind>
    <TargetParameterName>tray_gripper_holder</TargetParameterName>
    <ReferenceParameterName>tray_gripper</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffectorholder-location-changingstation.part_gripper_holder.changing_station_1</Name>
    <Kind>endeffectorholder-location-changingstation</Kind>
    <TargetParameterName>part_gripper_holder</TargetParameterName>
    <ReferenceParameterName>changing_station_1</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.endeffectorholder-location-changingstation.tray_gripper_holder.changing_station_1</Name>
    <Kind>endeffectorholder-location-changingstation</Kind>
    <TargetParameterName>tray_gripper_holder</TargetParameterName>
    <ReferenceParameterName>changing_station_1</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.kit-kittray.kit_a2b2c1.kit_tray_1</Name>
    <Kind>kit-kittray</Kind>
    <TargetParameterName>kit_a2b2c1</TargetParameterName>
    <ReferenceParameterName>kit_tray_1</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.kittray-location-lbwekt.kit_tray_1.empty_kit_tray_supply</Name>
    <Kind>kittray-location-lbwekt</Kind>
    <TargetParameterName>kit_tray_1</TargetParameterName>
    <ReferenceParameterName>empty_kit_tray_supply</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.lbwekt-not-empty.empty_kit_tray_supply</Name>
    <Kind>lbwekt-not-empty</Kind>
    <TargetParameterName>empty_kit_tray_supply</TargetParameterName>
  </Predicate>
  <Predicate>
    <Name>init.lbwk-not-full.finished_kit_receiver</Name>
    <Kind>lbwk-not-full</Kind>
    <TargetParameterName>finished_kit_receiver</TargetParameterName>
  </Predicate>
  <Predicate>
    <Name>init.origin-part.part_a_1.part_a_tray</Name>
    <Kind>origin-part</Kind>
    <TargetParameterName>part_a_1</TargetParameterName>
    <ReferenceParameterName>part_a_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.origin-part.part_a_2.part_a_tray</Name>
    <Kind>origin-part</Kind>
    <TargetParameterName>part_a_2</TargetParameterName>
    <ReferenceParameterName>part_a_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.origin-part.part_a_3.part_a_tray</Name>
    <Kind>origin-part</Kind>
    <TargetParameterName>part_a_3</TargetParameterName>
    <ReferenceParameterName>part_a_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.origin-part.part_a_4.part_a_tray</Name>
    <Kind>origin-part</Kind>
    <TargetParameterName>part_a_4</TargetParameterName>
    <ReferenceParameterName>part_a_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.origin-part.part_b_1.part_b_tray</Name>
    <Kind>origin-part</Kind>
    <TargetParameterName>part_b_1</TargetParameterName>
    <ReferenceParameterName>part_b_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.origin-part.part_b_2.part_b_tray</Name>
    <Kind>origin-part</Kind>
    <TargetParameterName>part_b_2</TargetParameterName>
    <ReferenceParameterName>part_b_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.origin-part.part_b_3.part_b_tray</Name>
    <Kind>origin-part</Kind>
    <TargetParameterName>part_b_3</TargetParameterName>
    <ReferenceParameterName>part_b_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.origin-part.part_b_4.part_b_tray</Name>
    <Kind>origin-part</Kind>
    <TargetParameterName>part_b_4</TargetParameterName>
    <ReferenceParameterName>part_b_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.origin-part.part_c_1.part_c_tray</Name>
    <Kind>origin-part</Kind>
    <TargetParameterName>part_c_1</TargetParameterName>
    <ReferenceParameterName>part_c_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.origin-part.part_c_2.part_c_tray</Name>
    <Kind>origin-part</Kind>
    <TargetParameterName>part_c_2</TargetParameterName>
    <ReferenceParameterName>part_c_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.origin-part.part_c_3.part_c_tray</Name>
    <Kind>origin-part</Kind>
    <TargetParameterName>part_c_3</TargetParameterName>
    <ReferenceParameterName>part_c_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.origin-part.part_c_4.part_c_tray</Name>
    <Kind>origin-part</Kind>
    <TargetParameterName>part_c_4</TargetParameterName>
    <ReferenceParameterName>part_c_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.part-location-partstray.part_a_1.part_a_tray</Name>
    <Kind>part-location-partstray</Kind>
    <TargetParameterName>part_a_1</TargetParameterName>
    <ReferenceParameterName>part_a_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.part-location-partstray.part_a_2.part_a_tray</Name>
    <Kind>part-location-partstray</Kind>
    <TargetParameterName>part_a_2</TargetParameterName>
    <ReferenceParameterName>part_a_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.part-location-partstray.part_a_3.part_a_tray</Name>
    <Kind>part-location-partstray</Kind>
    <TargetParameterName>part_a_3</TargetParameterName>
    <ReferenceParameterName>part_a_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.part-location-partstray.part_a_4.part_a_tray</Name>
    <Kind>part-location-partstray</Kind>
    <TargetParameterName>part_a_4</TargetParameterName>
    <ReferenceParameterName>part_a_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.part-location-partstray.part_b_1.part_b_tray</Name>
    <Kind>part-location-partstray</Kind>
    <TargetParameterName>part_b_1</TargetParameterName>
    <ReferenceParameterName>part_b_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.part-location-partstray.part_b_2.part_b_tray</Name>
    <Kind>part-location-partstray</Kind>
    <TargetParameterName>part_b_2</TargetParameterName>
    <ReferenceParameterName>part_b_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.part-location-partstray.part_b_3.part_b_tray</Name>
    <Kind>part-location-partstray</Kind>
    <TargetParameterName>part_b_3</TargetParameterName>
    <ReferenceParameterName>part_b_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.part-location-partstray.part_b_4.part_b_tray</Name>
    <Kind>part-location-partstray</Kind>
    <TargetParameterName>part_b_4</TargetParameterName>
    <ReferenceParameterName>part_b_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.part-location-partstray.part_c_1.part_c_tray</Name>
    <Kind>part-location-partstray</Kind>
    <TargetParameterName>part_c_1</TargetParameterName>
    <ReferenceParameterName>part_c_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.part-location-partstray.part_c_2.part_c_tray</Name>
    <Kind>part-location-partstray</Kind>
    <TargetParameterName>part_c_2</TargetParameterName>
    <ReferenceParameterName>part_c_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.part-location-partstray.part_c_3.part_c_tray</Name>
    <Kind>part-location-partstray</Kind>
    <TargetParameterName>part_c_3</TargetParameterName>
    <ReferenceParameterName>part_c_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.part-location-partstray.part_c_4.part_c_tray</Name>
    <Kind>part-location-partstray</Kind>
    <TargetParameterName>part_c_4</TargetParameterName>
    <ReferenceParameterName>part_c_tray</ReferenceParameterName>
  </Predicate>
  <Predicate>
    <Name>init.part-not-searched</Name>
    <Kind>part-not-searched</Kind>
  </Predicate>
  <Predicate>
    <Name>init.partstray-not-empty.part_a_tray</Name>
    <Kind>partstray-not-empty</Kind>
    <TargetParameterName>part_a_tray</TargetParameterName>
  </Predicate>
  <Predicate>
    <Name>init.partstray-not-empty.part_b_tray</Name>
    <Kind>partstray-not-empty</Kind>
    <TargetParameterName>part_b_tray</TargetParameterName>
  </Predicate>
  <Predicate>
    <Name>init.partstray-not-empty.part_c_tray</Name>
    <Kind>partstray-not-empty</Kind>
    <TargetParameterName>part_c_tray</TargetParameterName>
  </Predicate>
  <Predicate>
    <Name>init.robot-with-no-endeffector.robot_1</Name>
    <Kind>robot-with-no-endeffector</Kind>
    <TargetParameterName>robot_1</TargetParameterName>
  </Predicate>
  <Predicate>
    <Name>init.worktable-empty.work_table_1</Name>
    <Kind>worktable-empty</Kind>
    <TargetParameterName>work_table_1</TargetParameterName>
  </Predicate>
  <Function>
    <Name>init.capacity-kit.kit_a2b2c1.part_a_tray</Name>
    <Kind>capacity-kit</Kind>
    <TargetParameterName>kit_a2b2c1</TargetParameterName>
    <ReferenceParameterName>part_a_tray</ReferenceParameterName>
    <Value>2</Value>
  </Function>
  <Function>
    <Name>init.capacity-kit.kit_a2b2c1.part_b_tray</Name>
    <Kind>capacity-kit</Kind>
    <TargetParameterName>kit_a2b2c1</TargetParameterName>
    <ReferenceParameterName>part_b_tray</ReferenceParameterName>
    <Value>2</Value>
  </Function>
  <Function>
    <Name>init.capacity-kit.kit_a2b2c1.part_c_tray</Name>
    <Kind>capacity-kit</Kind>
    <TargetParameterName>kit_a2b2c1</TargetParameterName>
    <ReferenceParameterName>part_c_tray</ReferenceParameterName>
    <Value>1</Value>
  </Function>
  <Function>
    <Name>init.quantity-kit.kit_a2b2c1.part_a_tray</Name>
    <Kind>quantity-kit</Kind>
    <TargetParameterName>kit_a2b2c1</TargetParameterName>
    <ReferenceParameterName>part_a_tray</ReferenceParameterName>
    <Value>0</Value>
  </Function>
  <Function>
    <Name>init.quantity-kit.kit_a2b2c1.part_b_tray</Name>
    <Kind>quantity-kit</Kind>
    <TargetParameterName>kit_a2b2c1</TargetParameterName>
    <ReferenceParameterName>part_b_tray</ReferenceParameterName>
    <Value>0</Value>
  </Function>
  <Function>
    <Name>init.quantity-kit.kit_a2b2c1.part_c_tray</Name>
    <Kind>quantity-kit</Kind>
    <TargetParameterName>kit_a2b2c1</TargetParameterName>
    <ReferenceParameterName>part_c_tray</ReferenceParameterName>
    <Value>0</Value>
  </Function>
  <Function>
    <Name>init.quantity-partstray.part_a_tray</Name>
    <Kind>quantity-partstray</Kind>
    <TargetParameterName>part_a_tray</TargetParameterName>
    <Value>4</Value>
  </Function>
  <Function>
    <Name>init.quantity-partstray.part_b_tray</Name>
    <Kind>quantity-partstray</Kind>
    <TargetParameterName>part_b_tray</TargetParameterName>
    <Value>4</Value>
  </Function>
  <Function>
    <Name>init.quantity-partstray.part_c_tray</Name>
    <Kind>quantity-partstray</Kind>
    <TargetParameterName>part_c_tray</TargetParameterName>
    <Value>4</Value>
  </Function>
</s:KittingInit>
