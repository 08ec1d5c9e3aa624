<?xml version="1.0"?>
<robot name="rcs_demo">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="20"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/>
    </inertial>
  </link>
  <!-- an intermediate bracket: the thrusters hang off it -->
  <link name="bracket"/>
  <joint name="bracket_joint" type="fixed">
    <parent link="base_link"/>
    <child link="bracket"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
  </joint>
  <link name="rcs_a"/>
  <joint name="rcs_a_joint" type="fixed">
    <parent link="bracket"/>
    <child link="rcs_a"/>
    <!-- yaw 90 deg then pitch 90 deg: +z becomes +y -->
    <origin xyz="0 0.1 0" rpy="0 1.5707963267948966 1.5707963267948966"/>
  </joint>
  <link name="rcs_b"/>
  <joint name="rcs_b_joint" type="fixed">
    <parent link="bracket"/>
    <child link="rcs_b"/>
    <!-- roll 180 deg: +z becomes -z -->
    <origin xyz="0 -0.1 0" rpy="3.141592653589793 0 0"/>
  </joint>
  <gazebo>
    <plugin filename="gz-sim-spacecraft_thruster_model-system" name="gz::sim::systems::SpacecraftThrusterModel">
      <jointName>rcs_a_joint</jointName>
      <linkName>rcs_a</linkName>
      <actuatorNumber>0</actuatorNumber>
      <dutyCycleFrequency>10</dutyCycleFrequency>
      <maxThrust>2.0</maxThrust>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-spacecraft_thruster_model-system" name="gz::sim::systems::SpacecraftThrusterModel">
      <jointName>rcs_b_joint</jointName>
      <linkName>rcs_b</linkName>
      <actuatorNumber>1</actuatorNumber>
      <dutyCycleFrequency>10</dutyCycleFrequency>
      <maxThrust>3.0</maxThrust>
    </plugin>
  </gazebo>
</robot>
