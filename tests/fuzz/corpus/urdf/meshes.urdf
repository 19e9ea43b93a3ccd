<?xml version="1.0"?>
<robot name="meshes">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><geometry><mesh filename="cube.stl" scale="0.2 0.2 0.1"/></geometry><material name="red"/></visual>
    <collision><geometry><mesh filename="file://cube.obj"/></geometry></collision></link>
  <link name="arm"><inertial><mass value="0.5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><geometry><mesh filename="package://fuzz/cube.obj" scale="0.1 0.1 0.3"/></geometry></visual></link>
  <link name="hand"><inertial><mass value="0.1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><geometry><mesh filename="package://absent/hand.dae"/></geometry></visual>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="tip"><inertial><mass value="0.1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><geometry><mesh filename="absent.stl"/></geometry></visual></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="wrist" type="continuous"><parent link="arm"/><child link="hand"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/><mimic joint="shoulder" multiplier="2"/></joint>
  <joint name="finger" type="fixed"><parent link="hand"/><child link="tip"/><origin xyz="0.05 0 0.05"/></joint>
</robot>
