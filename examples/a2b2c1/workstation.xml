<?xml version="1.0" encoding="UTF-8"?>
<!--
  The a2b2c1 cell at the start of the plan (the scene of scenes/00-initial.json), written the way
  the NIST kitting workstation files are: no namespace, objects nested where NIST nests them
  (holders in the changing station, end effectors in their holders, parts in their parts trays),
  poses as PrimaryLocation elements with a Point, an XAxis and a ZAxis relative to the object
  named by RefObjectName, shapes as InternalShape elements or through a stock-keeping unit.

    kitcomp check-predicates examples/a2b2c1/workstation.xml

  reads it as it reads scenes/00-initial.json and finds the same relations; in no namespace, as
  NIST's files are, it is read by element names and not validated against kitcomp's schema.
  The workstation itself is the world frame.
-->
<KittingWorkstation xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <Name>kitting_workstation_1</Name>
  <PrimaryLocation xsi:type="RelativeLocationInType">
    <Name>kitting_workstation_1_location</Name>
    <RefObjectName>kitting_workstation_1</RefObjectName>
    <Description>The workstation is the world frame of everything in it.</Description>
  </PrimaryLocation>
  <AngleUnit>degree</AngleUnit>
  <LengthUnit>meter</LengthUnit>
  <WeightUnit>kilogram</WeightUnit>
  <WorkTable>
    <Name>work_table_1</Name>
    <PrimaryLocation xsi:type="PoseOnlyLocationType">
      <Name>work_table_1_pose</Name>
      <RefObjectName>kitting_workstation_1</RefObjectName>
      <Point><Name>work_table_1_point</Name><X>0.0</X><Y>0.0</Y><Z>0.0</Z></Point>
      <XAxis><Name>work_table_1_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
      <ZAxis><Name>work_table_1_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
    </PrimaryLocation>
    <InternalShape xsi:type="BoxyShapeType">
      <Name>shape_work_table_1</Name>
      <Length>1.0</Length><Width>0.8</Width><Height>0.75</Height><HasTop>false</HasTop>
    </InternalShape>
  </WorkTable>
  <Robot>
    <Name>robot_1</Name>
    <PrimaryLocation xsi:type="PoseOnlyLocationType">
      <Name>robot_1_pose</Name>
      <RefObjectName>kitting_workstation_1</RefObjectName>
      <Point><Name>robot_1_point</Name><X>0.0</X><Y>-0.2</Y><Z>1.2</Z></Point>
      <XAxis><Name>robot_1_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
      <ZAxis><Name>robot_1_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
    </PrimaryLocation>
    <InternalShape xsi:type="BoxyShapeType">
      <Name>shape_robot_1</Name>
      <Description>The tool volume: flange and the tool it carries</Description>
      <Length>0.12</Length><Width>0.12</Width><Height>0.2</Height><HasTop>false</HasTop>
    </InternalShape>
    <Description>The kitting robot</Description>
    <MaximumLoadWeight>7.0</MaximumLoadWeight>
  </Robot>
  <ChangingStation>
    <Name>changing_station_1</Name>
    <PrimaryLocation xsi:type="PoseOnlyLocationType">
      <Name>changing_station_1_pose</Name>
      <RefObjectName>kitting_workstation_1</RefObjectName>
      <Point><Name>changing_station_1_point</Name><X>-0.9</X><Y>0.0</Y><Z>0.0</Z></Point>
      <XAxis><Name>changing_station_1_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
      <ZAxis><Name>changing_station_1_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
    </PrimaryLocation>
    <InternalShape xsi:type="BoxyShapeType">
      <Name>shape_changing_station_1</Name>
      <Length>0.5</Length><Width>0.3</Width><Height>0.8</Height><HasTop>false</HasTop>
    </InternalShape>
    <EndEffectorHolder>
      <Name>part_gripper_holder</Name>
      <PrimaryLocation xsi:type="PoseOnlyLocationType">
        <Name>part_gripper_holder_pose</Name>
        <RefObjectName>changing_station_1</RefObjectName>
        <Point><Name>part_gripper_holder_point</Name><X>-0.1</X><Y>0.0</Y><Z>0.8</Z></Point>
        <XAxis><Name>part_gripper_holder_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
        <ZAxis><Name>part_gripper_holder_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
      </PrimaryLocation>
      <InternalShape xsi:type="BoxyShapeType">
        <Name>shape_part_gripper_holder</Name>
        <Length>0.12</Length><Width>0.12</Width><Height>0.1</Height><HasTop>false</HasTop>
      </InternalShape>
      <EndEffector xsi:type="VacuumEffectorSingleCupType">
        <Name>part_gripper</Name>
        <PrimaryLocation xsi:type="PoseOnlyLocationType">
          <Name>part_gripper_pose</Name>
          <RefObjectName>part_gripper_holder</RefObjectName>
          <Point><Name>part_gripper_point</Name><X>0.0</X><Y>0.0</Y><Z>0.0</Z></Point>
          <XAxis><Name>part_gripper_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
          <ZAxis><Name>part_gripper_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
        </PrimaryLocation>
        <InternalShape xsi:type="CylindricalShapeType">
          <Name>shape_part_gripper</Name>
          <Diameter>0.06</Diameter><Height>0.08</Height><HasTop>true</HasTop>
        </InternalShape>
        <Weight>0.2</Weight>
        <MaximumLoadWeight>1.0</MaximumLoadWeight>
      </EndEffector>
    </EndEffectorHolder>
    <EndEffectorHolder>
      <Name>tray_gripper_holder</Name>
      <PrimaryLocation xsi:type="PoseOnlyLocationType">
        <Name>tray_gripper_holder_pose</Name>
        <RefObjectName>changing_station_1</RefObjectName>
        <Point><Name>tray_gripper_holder_point</Name><X>0.1</X><Y>0.0</Y><Z>0.8</Z></Point>
        <XAxis><Name>tray_gripper_holder_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
        <ZAxis><Name>tray_gripper_holder_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
      </PrimaryLocation>
      <InternalShape xsi:type="BoxyShapeType">
        <Name>shape_tray_gripper_holder</Name>
        <Length>0.12</Length><Width>0.12</Width><Height>0.1</Height><HasTop>false</HasTop>
      </InternalShape>
      <EndEffector xsi:type="VacuumEffectorMultiCupType">
        <Name>tray_gripper</Name>
        <PrimaryLocation xsi:type="PoseOnlyLocationType">
          <Name>tray_gripper_pose</Name>
          <RefObjectName>tray_gripper_holder</RefObjectName>
          <Point><Name>tray_gripper_point</Name><X>0.0</X><Y>0.0</Y><Z>0.0</Z></Point>
          <XAxis><Name>tray_gripper_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
          <ZAxis><Name>tray_gripper_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
        </PrimaryLocation>
        <InternalShape xsi:type="BoxyShapeType">
          <Name>shape_tray_gripper</Name>
          <Length>0.1</Length><Width>0.08</Width><Height>0.08</Height><HasTop>false</HasTop>
        </InternalShape>
        <Weight>0.2</Weight>
        <MaximumLoadWeight>1.0</MaximumLoadWeight>
      </EndEffector>
    </EndEffectorHolder>
  </ChangingStation>
  <Sku>
    <Name>sku_kit_tray</Name>
    <Description>Kit tray</Description>
    <InternalShape xsi:type="BoxyShapeType">
      <Name>shape_sku_kit_tray</Name>
      <Length>0.3</Length><Width>0.2</Width><Height>0.05</Height><HasTop>false</HasTop>
    </InternalShape>
    <Weight>0.1</Weight>
  </Sku>
  <Sku>
    <Name>sku_parts_tray</Name>
    <Description>Parts tray</Description>
    <InternalShape xsi:type="BoxyShapeType">
      <Name>shape_sku_parts_tray</Name>
      <Length>0.3</Length><Width>0.2</Width><Height>0.05</Height><HasTop>false</HasTop>
    </InternalShape>
    <Weight>0.1</Weight>
  </Sku>
  <Sku>
    <Name>sku_part_a</Name>
    <Description>Part A</Description>
    <InternalShape xsi:type="BoxyShapeType">
      <Name>shape_sku_part_a</Name>
      <Length>0.04</Length><Width>0.04</Width><Height>0.02</Height><HasTop>false</HasTop>
    </InternalShape>
    <Weight>0.1</Weight>
  </Sku>
  <Sku>
    <Name>sku_part_b</Name>
    <Description>Part B</Description>
    <InternalShape xsi:type="BoxyShapeType">
      <Name>shape_sku_part_b</Name>
      <Length>0.04</Length><Width>0.04</Width><Height>0.02</Height><HasTop>false</HasTop>
    </InternalShape>
    <Weight>0.1</Weight>
  </Sku>
  <Sku>
    <Name>sku_part_c</Name>
    <Description>Part C</Description>
    <InternalShape xsi:type="CylindricalShapeType">
      <Name>shape_sku_part_c</Name>
      <Diameter>0.04</Diameter><Height>0.03</Height><HasTop>true</HasTop>
    </InternalShape>
    <Weight>0.1</Weight>
  </Sku>
  <Object xsi:type="BoxyObjectType">
    <Name>parts_stand</Name>
    <PrimaryLocation xsi:type="PoseOnlyLocationType">
      <Name>parts_stand_pose</Name>
      <RefObjectName>kitting_workstation_1</RefObjectName>
      <Point><Name>parts_stand_point</Name><X>0.0</X><Y>0.75</Y><Z>0.0</Z></Point>
      <XAxis><Name>parts_stand_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
      <ZAxis><Name>parts_stand_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
    </PrimaryLocation>
    <Length>0.8</Length>
    <Width>0.4</Width>
    <Height>0.7</Height>
  </Object>
  <Object xsi:type="LargeBoxWithEmptyKitTraysType">
    <Name>empty_kit_tray_supply</Name>
    <PrimaryLocation xsi:type="PoseOnlyLocationType">
      <Name>empty_kit_tray_supply_pose</Name>
      <RefObjectName>kitting_workstation_1</RefObjectName>
      <Point><Name>empty_kit_tray_supply_point</Name><X>0.9</X><Y>-0.25</Y><Z>0.0</Z></Point>
      <XAxis><Name>empty_kit_tray_supply_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
      <ZAxis><Name>empty_kit_tray_supply_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
    </PrimaryLocation>
    <InternalShape xsi:type="BoxyShapeType">
      <Name>shape_empty_kit_tray_supply</Name>
      <Length>0.4</Length><Width>0.3</Width><Height>0.2</Height><HasTop>false</HasTop>
    </InternalShape>
  </Object>
  <Object xsi:type="LargeBoxWithKitsType">
    <Name>finished_kit_receiver</Name>
    <PrimaryLocation xsi:type="PoseOnlyLocationType">
      <Name>finished_kit_receiver_pose</Name>
      <RefObjectName>kitting_workstation_1</RefObjectName>
      <Point><Name>finished_kit_receiver_point</Name><X>0.9</X><Y>0.3</Y><Z>0.0</Z></Point>
      <XAxis><Name>finished_kit_receiver_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
      <ZAxis><Name>finished_kit_receiver_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
    </PrimaryLocation>
    <InternalShape xsi:type="BoxyShapeType">
      <Name>shape_finished_kit_receiver</Name>
      <Length>0.5</Length><Width>0.4</Width><Height>0.2</Height><HasTop>false</HasTop>
    </InternalShape>
  </Object>
  <Object xsi:type="KitType">
    <Name>kit_a2b2c1</Name>
    <PrimaryLocation xsi:type="PoseOnlyLocationType">
      <Name>kit_a2b2c1_pose</Name>
      <RefObjectName>kit_tray_1</RefObjectName>
      <Point><Name>kit_a2b2c1_point</Name><X>0.0</X><Y>0.0</Y><Z>0.0</Z></Point>
      <XAxis><Name>kit_a2b2c1_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
      <ZAxis><Name>kit_a2b2c1_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
    </PrimaryLocation>
    <DesignName>kit_design_a2b2c1</DesignName>
    <KitTray>
      <Name>kit_tray_1</Name>
      <PrimaryLocation xsi:type="PoseLocationInType">
        <Name>kit_tray_1_pose</Name>
        <RefObjectName>empty_kit_tray_supply</RefObjectName>
        <Point><Name>kit_tray_1_point</Name><X>0.0</X><Y>0.0</Y><Z>0.0</Z></Point>
        <XAxis><Name>kit_tray_1_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
        <ZAxis><Name>kit_tray_1_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
      </PrimaryLocation>
      <SkuName>sku_kit_tray</SkuName>
      <SerialNumber>1</SerialNumber>
    </KitTray>
    <Finished>false</Finished>
  </Object>
  <Object xsi:type="PartsTrayType">
    <Name>part_a_tray</Name>
    <PrimaryLocation xsi:type="PoseLocationOnType">
      <Name>part_a_tray_pose</Name>
      <RefObjectName>parts_stand</RefObjectName>
      <Point><Name>part_a_tray_point</Name><X>-0.25</X><Y>0.0</Y><Z>0.7</Z></Point>
      <XAxis><Name>part_a_tray_x_axis</Name><I>0.0</I><J>1.0</J><K>0.0</K></XAxis>
      <ZAxis><Name>part_a_tray_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
    </PrimaryLocation>
    <SkuName>sku_parts_tray</SkuName>
    <Part>
      <Name>part_a_1</Name>
      <PrimaryLocation xsi:type="PoseLocationInType">
        <Name>part_a_1_pose</Name>
        <RefObjectName>part_a_tray</RefObjectName>
        <Point><Name>part_a_1_point</Name><X>-0.105</X><Y>0.0</Y><Z>0.0</Z></Point>
        <XAxis><Name>part_a_1_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
        <ZAxis><Name>part_a_1_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
      </PrimaryLocation>
      <SkuName>sku_part_a</SkuName>
    </Part>
    <Part>
      <Name>part_a_2</Name>
      <PrimaryLocation xsi:type="PoseLocationInType">
        <Name>part_a_2_pose</Name>
        <RefObjectName>part_a_tray</RefObjectName>
        <Point><Name>part_a_2_point</Name><X>-0.03499999999999999</X><Y>0.0</Y><Z>0.0</Z></Point>
        <XAxis><Name>part_a_2_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
        <ZAxis><Name>part_a_2_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
      </PrimaryLocation>
      <SkuName>sku_part_a</SkuName>
    </Part>
    <Part>
      <Name>part_a_3</Name>
      <PrimaryLocation xsi:type="PoseLocationInType">
        <Name>part_a_3_pose</Name>
        <RefObjectName>part_a_tray</RefObjectName>
        <Point><Name>part_a_3_point</Name><X>0.03500000000000002</X><Y>0.0</Y><Z>0.0</Z></Point>
        <XAxis><Name>part_a_3_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
        <ZAxis><Name>part_a_3_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
      </PrimaryLocation>
      <SkuName>sku_part_a</SkuName>
    </Part>
    <Part>
      <Name>part_a_4</Name>
      <PrimaryLocation xsi:type="PoseLocationInType">
        <Name>part_a_4_pose</Name>
        <RefObjectName>part_a_tray</RefObjectName>
        <Point><Name>part_a_4_point</Name><X>0.10500000000000002</X><Y>0.0</Y><Z>0.0</Z></Point>
        <XAxis><Name>part_a_4_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
        <ZAxis><Name>part_a_4_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
      </PrimaryLocation>
      <SkuName>sku_part_a</SkuName>
    </Part>
  </Object>
  <Object xsi:type="PartsTrayType">
    <Name>part_b_tray</Name>
    <PrimaryLocation xsi:type="PoseLocationOnType">
      <Name>part_b_tray_pose</Name>
      <RefObjectName>parts_stand</RefObjectName>
      <Point><Name>part_b_tray_point</Name><X>0.0</X><Y>0.0</Y><Z>0.7</Z></Point>
      <XAxis><Name>part_b_tray_x_axis</Name><I>0.0</I><J>1.0</J><K>0.0</K></XAxis>
      <ZAxis><Name>part_b_tray_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
    </PrimaryLocation>
    <SkuName>sku_parts_tray</SkuName>
    <Part>
      <Name>part_b_1</Name>
      <PrimaryLocation xsi:type="PoseLocationInType">
        <Name>part_b_1_pose</Name>
        <RefObjectName>part_b_tray</RefObjectName>
        <Point><Name>part_b_1_point</Name><X>-0.105</X><Y>0.0</Y><Z>0.0</Z></Point>
        <XAxis><Name>part_b_1_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
        <ZAxis><Name>part_b_1_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
      </PrimaryLocation>
      <SkuName>sku_part_b</SkuName>
    </Part>
    <Part>
      <Name>part_b_2</Name>
      <PrimaryLocation xsi:type="PoseLocationInType">
        <Name>part_b_2_pose</Name>
        <RefObjectName>part_b_tray</RefObjectName>
        <Point><Name>part_b_2_point</Name><X>-0.03499999999999999</X><Y>0.0</Y><Z>0.0</Z></Point>
        <XAxis><Name>part_b_2_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
        <ZAxis><Name>part_b_2_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
      </PrimaryLocation>
      <SkuName>sku_part_b</SkuName>
    </Part>
    <Part>
      <Name>part_b_3</Name>
      <PrimaryLocation xsi:type="PoseLocationInType">
        <Name>part_b_3_pose</Name>
        <RefObjectName>part_b_tray</RefObjectName>
        <Point><Name>part_b_3_point</Name><X>0.03500000000000002</X><Y>0.0</Y><Z>0.0</Z></Point>
        <XAxis><Name>part_b_3_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
        <ZAxis><Name>part_b_3_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
      </PrimaryLocation>
      <SkuName>sku_part_b</SkuName>
    </Part>
    <Part>
      <Name>part_b_4</Name>
      <PrimaryLocation xsi:type="PoseLocationInType">
        <Name>part_b_4_pose</Name>
        <RefObjectName>part_b_tray</RefObjectName>
        <Point><Name>part_b_4_point</Name><X>0.10500000000000002</X><Y>0.0</Y><Z>0.0</Z></Point>
        <XAxis><Name>part_b_4_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
        <ZAxis><Name>part_b_4_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
      </PrimaryLocation>
      <SkuName>sku_part_b</SkuName>
    </Part>
  </Object>
  <Object xsi:type="PartsTrayType">
    <Name>part_c_tray</Name>
    <PrimaryLocation xsi:type="PoseLocationOnType">
      <Name>part_c_tray_pose</Name>
      <RefObjectName>parts_stand</RefObjectName>
      <Point><Name>part_c_tray_point</Name><X>0.25</X><Y>0.0</Y><Z>0.7</Z></Point>
      <XAxis><Name>part_c_tray_x_axis</Name><I>0.0</I><J>1.0</J><K>0.0</K></XAxis>
      <ZAxis><Name>part_c_tray_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
    </PrimaryLocation>
    <SkuName>sku_parts_tray</SkuName>
    <Part>
      <Name>part_c_1</Name>
      <PrimaryLocation xsi:type="PoseLocationInType">
        <Name>part_c_1_pose</Name>
        <RefObjectName>part_c_tray</RefObjectName>
        <Point><Name>part_c_1_point</Name><X>-0.105</X><Y>0.0</Y><Z>0.0</Z></Point>
        <XAxis><Name>part_c_1_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
        <ZAxis><Name>part_c_1_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
      </PrimaryLocation>
      <SkuName>sku_part_c</SkuName>
    </Part>
    <Part>
      <Name>part_c_2</Name>
      <PrimaryLocation xsi:type="PoseLocationInType">
        <Name>part_c_2_pose</Name>
        <RefObjectName>part_c_tray</RefObjectName>
        <Point><Name>part_c_2_point</Name><X>-0.03499999999999999</X><Y>0.0</Y><Z>0.0</Z></Point>
        <XAxis><Name>part_c_2_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
        <ZAxis><Name>part_c_2_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
      </PrimaryLocation>
      <SkuName>sku_part_c</SkuName>
    </Part>
    <Part>
      <Name>part_c_3</Name>
      <PrimaryLocation xsi:type="PoseLocationInType">
        <Name>part_c_3_pose</Name>
        <RefObjectName>part_c_tray</RefObjectName>
        <Point><Name>part_c_3_point</Name><X>0.03500000000000002</X><Y>0.0</Y><Z>0.0</Z></Point>
        <XAxis><Name>part_c_3_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
        <ZAxis><Name>part_c_3_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
      </PrimaryLocation>
      <SkuName>sku_part_c</SkuName>
    </Part>
    <Part>
      <Name>part_c_4</Name>
      <PrimaryLocation xsi:type="PoseLocationInType">
        <Name>part_c_4_pose</Name>
        <RefObjectName>part_c_tray</RefObjectName>
        <Point><Name>part_c_4_point</Name><X>0.10500000000000002</X><Y>0.0</Y><Z>0.0</Z></Point>
        <XAxis><Name>part_c_4_x_axis</Name><I>1.0</I><J>0.0</J><K>0.0</K></XAxis>
        <ZAxis><Name>part_c_4_z_axis</Name><I>0.0</I><J>0.0</J><K>1.0</K></ZAxis>
      </PrimaryLocation>
      <SkuName>sku_part_c</SkuName>
    </Part>
  </Object>
</KittingWorkstation>
