<?xml version="1.0" encoding="ISO-8859-1"?>
<!DOCTYPE action SYSTEM "vartAnimation.dtd">
<!-- A cyclic V-ART joint-mover action (a nod and a glance), in the older VPat style: the
     interpolation element carries the joint movement's overshoot and offset, DOF ids are
     spelled out (FLEXION, ADDUCTION), and each cycle starts from wherever the head is. -->
<action action_name="nod" speed="1.0000" cycle="true">
  <joint_movement joint_name="headJoint" duration="1.6000">
    <interpolation type="ease-in_ease-out">
      <overshoot value="0.1500"/>
      <offset value="0.0000"/>
    </interpolation>
    <dof_movement dofID="FLEXION" initialTime="0.0000" finalTime="0.4000" finalPosition="0.6500"/>
    <dof_movement dofID="FLEXION" initialTime="0.4000" finalTime="0.8000" finalPosition="0.4545"/>
  </joint_movement>
  <joint_movement joint_name="headJoint" duration="1.6000">
    <interpolation type="linear"/>
    <dof_movement dofID="TWIST" initialTime="0.1000" finalTime="0.5000" finalPosition="0.6500">
      <noise amplitude="0.0200" length="0.5000"/>
    </dof_movement>
    <dof_movement dofID="TWIST" initialTime="0.6000" finalTime="1.0000" finalPosition="0.5000"/>
  </joint_movement>
  <joint_movement joint_name="chestJoint" duration="0.8000" interpolation="range_sine">
    <dof_movement dofID="ADDUCTION" initialTime="0.0000" finalTime="1.0000" finalPosition="0.5500" keyframe="0"/>
  </joint_movement>
</action>
