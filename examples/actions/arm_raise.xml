<?xml version="1.0"?>
<!DOCTYPE action SYSTEM "vpatAnimation.dtd">
<!-- A V-ART joint-mover action written the way real files are: the DOCTYPE names a DTD that is
     not here, interpolation is an attribute on one joint_movement and a child on another, the
     same joint_movement appears twice, ActionBuilder's keyframe="0", numbers like 3.0000. -->
<action action_name="arm_raise" speed="1.0000" cycle="false">
  <joint_movement joint_name="R_armJoint" duration="2.0000" interpolation="ease-in_ease-out">
    <dof_movement dofID="FLEX" initialTime="0.0000" finalTime="0.5000" finalPosition="0.6000" keyframe="0"/>
    <dof_movement dofID="FLEX" initialTime="0.6000" finalTime="1.0000" finalPosition="0.2500" keyframe="0"/>
    <dof_movement dofID="ADDUCTION" initialTime="0.1000" finalTime="0.9000" finalPosition="0.7000" keyframe="0">
      <error overshoot="0.1000" offset="0.0000" peak_time="0.8000"/>
    </dof_movement>
  </joint_movement>
  <joint_movement joint_name="R_forearmJoint" duration="1.5000">
    <interpolation type="linear"/>
    <dof_movement dofID="FLEXION" initialTime="0.2000" finalTime="0.8000" finalPosition="0.5000" keyframe="0"/>
  </joint_movement>
  <joint_movement joint_name="R_forearmJoint" duration="1.5000">
    <interpolation type="linear"/>
    <dof_movement dofID="FLEXION" initialTime="0.2000" finalTime="0.8000" finalPosition="0.5000" keyframe="0"/>
  </joint_movement>
  <joint_movement joint_name="headJoint" duration="2.0000">
    <interpolation type="range_sine"/>
    <dof_movement dofID="TWIST" initialTime="0.0000" finalTime="1.0000" finalPosition="0.6500" keyframe="0">
      <noise amplitude="0.0400" length="0.2500"/>
    </dof_movement>
  </joint_movement>
</action>
