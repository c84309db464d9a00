<?xml version="1.0" encoding="UTF-8"?>
<!-- A keyframe action (the thesis' format): the right arm waves three times.
     Catmull-Rom by default; the forearm's keys use TCB with some tension, the hand eases. -->
<action action_name="wave" speed="1" cycle="false" numframes="5">
  <interpolation type="catmull-rom"/>
  <track joint_name="R_forearmJoint" interpolation="tcb" tension="0.3"/>
  <track joint_name="R_handJoint" dofID="FLEX" interpolation="ease-in_ease-out" delay="0.1"/>
  <marker name="top" time="0.6"/>
  <frame time="0">
    <joint joint_name="R_armJoint">
      <dof dofID="FLEX" position="0.2273"/>
      <dof dofID="ADDUCT" position="0.85"/>
    </joint>
    <joint joint_name="R_forearmJoint">
      <dof dofID="FLEX" position="0.0"/>
    </joint>
    <joint joint_name="R_handJoint">
      <dof dofID="FLEX" position="0.4667"/>
    </joint>
  </frame>
  <frame time="0.6">
    <joint joint_name="R_armJoint">
      <dof dofID="FLEX" position="0.45"/>
      <dof dofID="ADDUCT" position="0.35"/>
    </joint>
    <joint joint_name="R_forearmJoint">
      <dof dofID="FLEX" position="0.6"/>
    </joint>
  </frame>
  <frame time="1.0">
    <joint joint_name="R_forearmJoint">
      <dof dofID="FLEX" position="0.3"/>
    </joint>
    <joint joint_name="R_handJoint">
      <dof dofID="FLEX" position="0.7"/>
    </joint>
  </frame>
  <frame time="1.4">
    <joint joint_name="R_forearmJoint">
      <dof dofID="FLEX" position="0.6"/>
    </joint>
    <joint joint_name="R_handJoint">
      <dof dofID="FLEX" position="0.3"/>
    </joint>
  </frame>
  <frame time="2.2">
    <joint joint_name="R_armJoint">
      <dof dofID="FLEX" position="0.2273"/>
      <dof dofID="ADDUCT" position="0.85"/>
    </joint>
    <joint joint_name="R_forearmJoint">
      <dof dofID="FLEX" position="0.0"/>
    </joint>
    <joint joint_name="R_handJoint">
      <dof dofID="FLEX" position="0.4667"/>
    </joint>
  </frame>
</action>
