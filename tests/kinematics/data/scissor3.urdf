<?xml version="1.0"?>
<!-- Test hand in the style of a three-finger adaptive gripper: fingers B and C on scissor joints
     (C mirrors B), finger A fixed opposite them, three flex joints per finger. Boxes only.
     Finger C's flex axes point the other way (closing = decreasing angle), and its first joint
     cannot reach 0 (limits [-1.22, -0.05]). Written for the kinematics and planning tests. -->
<robot name="scissor3">
  <link name="palm"><collision><origin xyz="0 0 0.02"/><geometry><box size="0.12 0.11 0.04"/></geometry></collision></link>
  <link name="A_base"><collision><origin xyz="0 0 0.005"/><geometry><box size="0.024 0.024 0.01"/></geometry></collision></link>
  <joint name="A_mount" type="fixed"><parent link="palm"/><child link="A_base"/><origin xyz="-0.045 0 0.04"/></joint>
  <link name="A_1"><collision><origin xyz="0 0 0.0285"/><geometry><box size="0.02 0.018 0.057"/></geometry></collision></link>
  <joint name="A_j1" type="revolute"><parent link="A_base"/><child link="A_1"/>
    <origin xyz="0 0 0.01"/><axis xyz="0 1 0"/><limit lower="0" upper="1.22" effort="1" velocity="1"/></joint>
  <link name="A_2"><collision><origin xyz="0 0 0.019"/><geometry><box size="0.02 0.018 0.038"/></geometry></collision></link>
  <joint name="A_j2" type="revolute"><parent link="A_1"/><child link="A_2"/>
    <origin xyz="0 0 0.057"/><axis xyz="0 1 0"/><limit lower="0" upper="1.57" effort="1" velocity="1"/></joint>
  <link name="A_3"><collision><origin xyz="0 0 0.011"/><geometry><box size="0.02 0.018 0.022"/></geometry></collision></link>
  <joint name="A_j3" type="revolute"><parent link="A_2"/><child link="A_3"/>
    <origin xyz="0 0 0.038"/><axis xyz="0 1 0"/><limit lower="-0.96" upper="0.75" effort="1" velocity="1"/></joint>
  <link name="B_base"><collision><origin xyz="0 0 0.005"/><geometry><box size="0.024 0.024 0.01"/></geometry></collision></link>
  <joint name="scissor_b" type="revolute"><parent link="palm"/><child link="B_base"/>
    <origin xyz="0.04 0.035 0.04"/><axis xyz="0 0 1"/><limit lower="-0.3" upper="0.3" effort="1" velocity="1"/></joint>
  <link name="B_1"><collision><origin xyz="0 0 0.0285"/><geometry><box size="0.02 0.018 0.057"/></geometry></collision></link>
  <joint name="B_j1" type="revolute"><parent link="B_base"/><child link="B_1"/>
    <origin xyz="0 0 0.01"/><axis xyz="0 -1 0"/><limit lower="0" upper="1.22" effort="1" velocity="1"/></joint>
  <link name="B_2"><collision><origin xyz="0 0 0.019"/><geometry><box size="0.02 0.018 0.038"/></geometry></collision></link>
  <joint name="B_j2" type="revolute"><parent link="B_1"/><child link="B_2"/>
    <origin xyz="0 0 0.057"/><axis xyz="0 -1 0"/><limit lower="0" upper="1.57" effort="1" velocity="1"/></joint>
  <link name="B_3"><collision><origin xyz="0 0 0.011"/><geometry><box size="0.02 0.018 0.022"/></geometry></collision></link>
  <joint name="B_j3" type="revolute"><parent link="B_2"/><child link="B_3"/>
    <origin xyz="0 0 0.038"/><axis xyz="0 -1 0"/><limit lower="-0.96" upper="0.75" effort="1" velocity="1"/></joint>
  <link name="C_base"><collision><origin xyz="0 0 0.005"/><geometry><box size="0.024 0.024 0.01"/></geometry></collision></link>
  <joint name="scissor_c" type="revolute"><parent link="palm"/><child link="C_base"/>
    <origin xyz="0.04 -0.035 0.04"/><axis xyz="0 0 1"/><limit lower="-0.3" upper="0.3" effort="1" velocity="1"/><mimic joint="scissor_b" multiplier="-1"/></joint>
  <link name="C_1"><collision><origin xyz="0 0 0.0285"/><geometry><box size="0.02 0.018 0.057"/></geometry></collision></link>
  <joint name="C_j1" type="revolute"><parent link="C_base"/><child link="C_1"/>
    <origin xyz="0 0 0.01"/><axis xyz="0 1 0"/><limit lower="-1.22" upper="-0.05" effort="1" velocity="1"/></joint>
  <link name="C_2"><collision><origin xyz="0 0 0.019"/><geometry><box size="0.02 0.018 0.038"/></geometry></collision></link>
  <joint name="C_j2" type="revolute"><parent link="C_1"/><child link="C_2"/>
    <origin xyz="0 0 0.057"/><axis xyz="0 1 0"/><limit lower="-1.57" upper="0" effort="1" velocity="1"/></joint>
  <link name="C_3"><collision><origin xyz="0 0 0.011"/><geometry><box size="0.02 0.018 0.022"/></geometry></collision></link>
  <joint name="C_j3" type="revolute"><parent link="C_2"/><child link="C_3"/>
    <origin xyz="0 0 0.038"/><axis xyz="0 1 0"/><limit lower="-0.75" upper="0.96" effort="1" velocity="1"/></joint>
</robot>
