<?xml version="1.0"?>
<robot name="rex_arm">
  <material name="grey"><color rgba="0.4 0.4 0.4 1"/></material>
  <material name="yellow"><color rgba="0.9 0.7 0.1 1"/></material>
  <material name="steel"><color rgba="0.7 0.7 0.75 1"/></material>
  <material name="blue"><color rgba="0.2 0.3 0.8 1"/></material>
  <material name="red"><color rgba="0.8 0.2 0.2 1"/></material>
  <link name="site"/>
  <joint name="site_to_base" type="fixed"><parent link="site"/><child link="base_link"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <link name="base_link">
    <inertial><origin xyz="-2.0000 0.0000 0.7000"/><mass value="6000.0"/><inertia ixx="2740.0000" ixy="0" ixz="0" iyy="12820.0000" iyz="0" izz="14920.0000"/></inertial>
    <visual><origin xyz="-2.0000 0.0000 0.7000" rpy="0 0 0"/><geometry><box size="5.0 2.2 0.8"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="-2.0000 0.0000 0.7000" rpy="0 0 0"/><geometry><box size="5.0 2.2 0.8"/></geometry></collision>
  </link>
  <link name="tool_rack">
    <inertial><origin xyz="-1.6000 0.7500 1.4000"/><mass value="150.0"/><inertia ixx="7.6250" ixy="0" ixz="0" iyy="14.6250" iyz="0" izz="13.2500"/></inertial>
    <visual><origin xyz="-1.6000 0.7500 1.4000" rpy="0 0 0"/><geometry><box size="0.9 0.5 0.6"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="-1.6000 0.7500 1.4000" rpy="0 0 0"/><geometry><box size="0.9 0.5 0.6"/></geometry></collision>
  </link>
  <joint name="rack_joint" type="fixed"><parent link="base_link"/><child link="tool_rack"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <link name="turret">
    <inertial><origin xyz="0.0000 0.0000 0.2500"/><mass value="400.0"/><inertia ixx="24.3333" ixy="0" ixz="0" iyy="24.3333" iyz="0" izz="32.0000"/></inertial>
    <visual><origin xyz="0.0000 0.0000 0.2500" rpy="0 0 0"/><geometry><cylinder radius="0.4" length="0.5"/></geometry><material name="yellow"/></visual>
    <collision><origin xyz="0.0000 0.0000 0.2500" rpy="0 0 0"/><geometry><cylinder radius="0.4" length="0.5"/></geometry></collision>
  </link>
  <joint name="slew" type="revolute"><parent link="base_link"/><child link="turret"/><origin xyz="0 0 1.1" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3.05" upper="3.05" velocity="0.6" effort="30000.0"/></joint>
  <link name="boom">
    <inertial><origin xyz="1.1000 0.0000 0.0000"/><mass value="350.0"/><inertia ixx="4.4479" ixy="0" ixz="0" iyy="143.7917" iyz="0" izz="142.9896"/></inertial>
    <visual><origin xyz="1.1000 0.0000 0.0000" rpy="0 0 0"/><geometry><box size="2.2 0.25 0.3"/></geometry><material name="yellow"/></visual>
    <collision><origin xyz="1.1000 0.0000 0.0000" rpy="0 0 0"/><geometry><box size="2.2 0.25 0.3"/></geometry></collision>
  </link>
  <joint name="boom_lift" type="revolute"><parent link="turret"/><child link="boom"/><origin xyz="0.25 0 0.5" rpy="0 0 0"/><axis xyz="0 -1 0"/><limit lower="-0.6" upper="1.4" velocity="0.4" effort="60000.0"/></joint>
  <link name="stick">
    <inertial><origin xyz="0.7500 0.0000 0.0000"/><mass value="180.0"/><inertia ixx="1.3260" ixy="0" ixz="0" iyy="34.4760" iyz="0" izz="34.3500"/></inertial>
    <visual><origin xyz="0.7500 0.0000 0.0000" rpy="0 0 0"/><geometry><box size="1.5 0.2 0.22"/></geometry><material name="yellow"/></visual>
    <collision><origin xyz="0.7500 0.0000 0.0000" rpy="0 0 0"/><geometry><box size="1.5 0.2 0.22"/></geometry></collision>
  </link>
  <joint name="stick_fold" type="revolute"><parent link="boom"/><child link="stick"/><origin xyz="2.2 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="0.1" upper="2.95" velocity="0.5" effort="30000.0"/></joint>
  <link name="telescope">
    <inertial><origin xyz="0.6500 0.0000 0.0000"/><mass value="90.0"/><inertia ixx="0.2160" ixy="0" ixz="0" iyy="12.7830" iyz="0" izz="12.7830"/></inertial>
    <visual><origin xyz="0.6500 0.0000 0.0000" rpy="0 0 0"/><geometry><box size="1.3 0.12 0.12"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="0.6500 0.0000 0.0000" rpy="0 0 0"/><geometry><box size="1.3 0.12 0.12"/></geometry></collision>
  </link>
  <joint name="telescope_extend" type="prismatic"><parent link="stick"/><child link="telescope"/><origin xyz="0.2 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="0.0" upper="1.2" velocity="0.3" effort="20000.0"/></joint>
  <link name="wrist_pitch_link">
    <inertial><origin xyz="0.0600 0.0000 0.0000"/><mass value="30.0"/><inertia ixx="0.1280" ixy="0" ixz="0" iyy="0.1000" iyz="0" izz="0.1000"/></inertial>
    <visual><origin xyz="0.0600 0.0000 0.0000" rpy="0 0 0"/><geometry><box size="0.12 0.16 0.16"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0.0600 0.0000 0.0000" rpy="0 0 0"/><geometry><box size="0.12 0.16 0.16"/></geometry></collision>
  </link>
  <joint name="wrist_pitch" type="revolute"><parent link="telescope"/><child link="wrist_pitch_link"/><origin xyz="1.3 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-2.6" upper="2.6" velocity="1.0" effort="4000.0"/></joint>
  <link name="wrist_yaw_link">
    <inertial><origin xyz="0.0600 0.0000 0.0000"/><mass value="25.0"/><inertia ixx="0.0938" ixy="0" ixz="0" iyy="0.0769" iyz="0" izz="0.0769"/></inertial>
    <visual><origin xyz="0.0600 0.0000 0.0000" rpy="0 0 0"/><geometry><box size="0.12 0.15 0.15"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0.0600 0.0000 0.0000" rpy="0 0 0"/><geometry><box size="0.12 0.15 0.15"/></geometry></collision>
  </link>
  <joint name="wrist_yaw" type="revolute"><parent link="wrist_pitch_link"/><child link="wrist_yaw_link"/><origin xyz="0.12 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2.9" upper="2.9" velocity="1.0" effort="3000.0"/></joint>
  <link name="flange">
    <inertial><origin xyz="0.0300 0.0000 0.0000"/><mass value="15.0"/><inertia ixx="0.0607" ixy="0" ixz="0" iyy="0.0349" iyz="0" izz="0.0349"/></inertial>
    <visual><origin xyz="0.0300 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.09" length="0.06"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0.0300 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.09" length="0.06"/></geometry></collision>
  </link>
  <joint name="tool_roll" type="revolute"><parent link="wrist_yaw_link"/><child link="flange"/><origin xyz="0.12 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="-3.1" upper="3.1" velocity="1.5" effort="1500.0"/></joint>
  <link name="scanner">
    <inertial><origin xyz="0.2350 0.0000 0.0000"/><mass value="20.0"/><inertia ixx="0.0160" ixy="0" ixz="0" iyy="0.2122" iyz="0" izz="0.2122"/></inertial>
    <visual><origin xyz="0.2350 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.35"/></geometry><material name="red"/></visual>
    <collision><origin xyz="0.2350 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.35"/></geometry></collision>
  </link>
  <link name="scanner_head">
    <inertial><origin xyz="0.4500 0.0000 0.0000"/><mass value="25.0"/><inertia ixx="1.5000" ixy="0" ixz="0" iyy="0.7633" iyz="0" izz="0.7633"/></inertial>
    <visual><origin xyz="0.4500 0.0000 0.0000" rpy="0 0 0"/><geometry><box size="0.08 0.6 0.6"/></geometry><material name="red"/></visual>
    <collision><origin xyz="0.4500 0.0000 0.0000" rpy="0 0 0"/><geometry><box size="0.08 0.6 0.6"/></geometry></collision>
  </link>
  <joint name="scanner_mount" type="fixed"><parent link="flange"/><child link="scanner"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <joint name="scanner_head_joint" type="fixed"><parent link="scanner"/><child link="scanner_head"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <link name="scanner_tcp"/>
  <joint name="scanner_tcp_joint" type="fixed"><parent link="scanner"/><child link="scanner_tcp"/><origin xyz="0.49 0 0" rpy="0 1.5707963267948966 0"/></joint>
  <link name="primary">
    <inertial><origin xyz="0.3350 0.0000 0.0000"/><mass value="40.0"/><inertia ixx="0.0500" ixy="0" ixz="0" iyy="1.0333" iyz="0" izz="1.0333"/></inertial>
    <visual><origin xyz="0.3350 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.55"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="0.3350 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.55"/></geometry></collision>
  </link>
  <link name="primary_cutter">
    <inertial><origin xyz="0.7600 0.0000 0.0000"/><mass value="35.0"/><inertia ixx="0.3937" ixy="0" ixz="0" iyy="0.4594" iyz="0" izz="0.4594"/></inertial>
    <visual><origin xyz="0.7600 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.15" length="0.3"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="0.7600 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.15" length="0.3"/></geometry></collision>
  </link>
  <joint name="primary_mount" type="fixed"><parent link="flange"/><child link="primary"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <joint name="primary_cutter_joint" type="fixed"><parent link="primary"/><child link="primary_cutter"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <link name="primary_tcp"/>
  <joint name="primary_tcp_joint" type="fixed"><parent link="primary"/><child link="primary_tcp"/><origin xyz="0.91 0 0" rpy="0 1.5707963267948966 0"/></joint>
  <link name="secondary">
    <inertial><origin xyz="0.8100 0.0000 0.0000"/><mass value="18.0"/><inertia ixx="0.0081" ixy="0" ixz="0" iyy="3.3790" iyz="0" izz="3.3790"/></inertial>
    <visual><origin xyz="0.8100 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.03" length="1.5"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="0.8100 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.03" length="1.5"/></geometry></collision>
  </link>
  <link name="secondary_cutter">
    <inertial><origin xyz="1.6200 0.0000 0.0000"/><mass value="0.001"/><inertia ixx="0.0000" ixy="0" ixz="0" iyy="0.0000" iyz="0" izz="0.0000"/></inertial>
    <visual><origin xyz="1.6200 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.12"/></geometry><material name="red"/></visual>
    <collision><origin xyz="1.6200 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.12"/></geometry></collision>
  </link>
  <joint name="secondary_mount" type="fixed"><parent link="flange"/><child link="secondary"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <joint name="secondary_cutter_joint" type="fixed"><parent link="secondary"/><child link="secondary_cutter"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <link name="secondary_tcp"/>
  <joint name="secondary_tcp_joint" type="fixed"><parent link="secondary"/><child link="secondary_tcp"/><origin xyz="1.66 0 0" rpy="0 1.5707963267948966 0"/></joint>
  <link name="vacuum">
    <inertial><origin xyz="0.8100 0.0000 0.0000"/><mass value="30.0"/><inertia ixx="0.1185" ixy="0" ixz="0" iyy="5.6843" iyz="0" izz="5.6843"/></inertial>
    <visual><origin xyz="0.8100 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.0889" length="1.5"/></geometry><material name="yellow"/></visual>
    <collision><origin xyz="0.8100 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.0889" length="1.5"/></geometry></collision>
  </link>
  <link name="vacuum_cutter">
    <inertial><origin xyz="1.6350 0.0000 0.0000"/><mass value="0.001"/><inertia ixx="0.0000" ixy="0" ixz="0" iyy="0.0000" iyz="0" izz="0.0000"/></inertial>
    <visual><origin xyz="1.6350 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.1016" length="0.15"/></geometry><material name="yellow"/></visual>
    <collision><origin xyz="1.6350 0.0000 0.0000" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.1016" length="0.15"/></geometry></collision>
  </link>
  <joint name="vacuum_mount" type="fixed"><parent link="flange"/><child link="vacuum"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <joint name="vacuum_cutter_joint" type="fixed"><parent link="vacuum"/><child link="vacuum_cutter"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <link name="vacuum_tcp"/>
  <joint name="vacuum_tcp_joint" type="fixed"><parent link="vacuum"/><child link="vacuum_tcp"/><origin xyz="1.66 0 0" rpy="0 1.5707963267948966 0"/></joint>
</robot>
