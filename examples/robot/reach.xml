<?xml version="1.0" encoding="UTF-8"?>
<!-- A joint-mover action (V-ART's format) for robot.xml: the arm turns, reaches down and back,
     the wrist spins. Times are fractions of each joint movement's duration (seconds). -->
<action action_name="reach" speed="1" cycle="true" model="robot.xml">
  <joint_movement joint_name="baseJoint" duration="4">
    <interpolation type="ease-in_ease-out"/>
    <dof_movement dofID="FLEX" initialTime="0" finalTime="0.5" finalPosition="0.62"/>
    <dof_movement dofID="FLEX" initialTime="0.5" finalTime="1" finalPosition="0.5"/>
  </joint_movement>
  <joint_movement joint_name="shoulderJoint" duration="4">
    <interpolation type="ease-in_ease-out"/>
    <dof_movement dofID="FLEX" initialTime="0" finalTime="0.4" finalPosition="0.78"/>
    <dof_movement dofID="FLEX" initialTime="0.6" finalTime="1" finalPosition="0.5"/>
    <dof_movement dofID="ADDUCT" initialTime="0.2" finalTime="0.7" finalPosition="0.35"/>
    <dof_movement dofID="ADDUCT" initialTime="0.7" finalTime="1" finalPosition="0.5"/>
  </joint_movement>
  <joint_movement joint_name="elbowJoint" duration="4">
    <interpolation type="linear"/>
    <dof_movement dofID="FLEX" initialTime="0.1" finalTime="0.45" finalPosition="0.45"/>
    <dof_movement dofID="FLEX" initialTime="0.55" finalTime="0.95" finalPosition="0.846"/>
  </joint_movement>
  <joint_movement joint_name="wristJoint" duration="4">
    <interpolation type="range_sine"/>
    <dof_movement dofID="FLEX" initialTime="0.3" finalTime="0.6" finalPosition="0.75"/>
    <dof_movement dofID="FLEX" initialTime="0.6" finalTime="0.9" finalPosition="0.5"/>
    <dof_movement dofID="TWIST" initialTime="0" finalTime="1" finalPosition="0.9"/>
  </joint_movement>
</action>
