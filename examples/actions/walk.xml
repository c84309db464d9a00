<?xml version='1.0' encoding='UTF-8'?>
<!-- The built-in walk (varteng.walk_action()) as a keyframe file: 1.1 s a cycle, periodic
     Catmull-Rom, markers at each heel strike. Edit it and play it with `varteng play`. -->
<action action_name="walk" speed="1" cycle="true" numframes="9" duration="1.1">
  <interpolation type="catmull-rom"/>
  <marker name="right_heel_strike" time="0"/>
  <marker name="left_heel_strike" time="0.55"/>
  <frame time="0">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.3733333333333334"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.13333333333333333"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.028571428571428574"/>
    </joint>
    <joint joint_name="L_legJoint">
      <dof dofID="FLEX" position="0.21428571428571427"/>
    </joint>
    <joint joint_name="R_footJoint">
      <dof dofID="FLEX" position="0.6923076923076923"/>
    </joint>
    <joint joint_name="L_footJoint">
      <dof dofID="FLEX" position="0.6153846153846153"/>
    </joint>
    <joint joint_name="R_armJoint">
      <dof dofID="FLEX" position="0.17272727272727273"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="L_armJoint">
      <dof dofID="FLEX" position="0.2818181818181818"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="R_forearmJoint">
      <dof dofID="FLEX" position="0.10344827586206895"/>
    </joint>
    <joint joint_name="L_forearmJoint">
      <dof dofID="FLEX" position="0.17241379310344826"/>
    </joint>
    <joint joint_name="chestJoint">
      <dof dofID="TWIST" position="0.44285714285714284"/>
    </joint>
    <joint joint_name="bellyJoint">
      <dof dofID="ADDUCT" position="0.5"/>
    </joint>
    <joint joint_name="headJoint">
      <dof dofID="FLEX" position="0.4954545454545454"/>
      <dof dofID="TWIST" position="0.5214285714285715"/>
    </joint>
  </frame>
  <frame time="0.1375">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.3381861470757191"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.16848051959094762"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.10714285714285714"/>
    </joint>
    <joint joint_name="L_legJoint">
      <dof dofID="FLEX" position="0.3928571428571429"/>
    </joint>
    <joint joint_name="R_footJoint">
      <dof dofID="FLEX" position="0.6307692307692307"/>
    </joint>
    <joint joint_name="L_footJoint">
      <dof dofID="FLEX" position="0.46153846153846156"/>
    </joint>
    <joint joint_name="R_armJoint">
      <dof dofID="FLEX" position="0.18870326648073377"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="L_armJoint">
      <dof dofID="FLEX" position="0.26584218806472076"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="R_forearmJoint">
      <dof dofID="FLEX" position="0.11354804202805008"/>
    </joint>
    <joint joint_name="L_forearmJoint">
      <dof dofID="FLEX" position="0.16231402693746713"/>
    </joint>
    <joint joint_name="chestJoint">
      <dof dofID="TWIST" position="0.4595938982179115"/>
    </joint>
    <joint joint_name="bellyJoint">
      <dof dofID="ADDUCT" position="0.5235702260395516"/>
    </joint>
    <joint joint_name="headJoint">
      <dof dofID="FLEX" position="0.4818181818181818"/>
      <dof dofID="TWIST" position="0.5151522881682832"/>
    </joint>
  </frame>
  <frame time="0.275">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.25333333333333335"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.25333333333333335"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.07142857142857142"/>
    </joint>
    <joint joint_name="L_legJoint">
      <dof dofID="FLEX" position="0.41428571428571437"/>
    </joint>
    <joint joint_name="R_footJoint">
      <dof dofID="FLEX" position="0.7538461538461538"/>
    </joint>
    <joint joint_name="L_footJoint">
      <dof dofID="FLEX" position="0.6923076923076923"/>
    </joint>
    <joint joint_name="R_armJoint">
      <dof dofID="FLEX" position="0.22727272727272727"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="L_armJoint">
      <dof dofID="FLEX" position="0.22727272727272727"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="R_forearmJoint">
      <dof dofID="FLEX" position="0.1379310344827586"/>
    </joint>
    <joint joint_name="L_forearmJoint">
      <dof dofID="FLEX" position="0.1379310344827586"/>
    </joint>
    <joint joint_name="chestJoint">
      <dof dofID="TWIST" position="0.5"/>
    </joint>
    <joint joint_name="bellyJoint">
      <dof dofID="ADDUCT" position="0.5333333333333334"/>
    </joint>
    <joint joint_name="headJoint">
      <dof dofID="FLEX" position="0.4681818181818182"/>
      <dof dofID="TWIST" position="0.5"/>
    </joint>
  </frame>
  <frame time="0.41250000000000003">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.16848051959094765"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.33818614707571903"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.042857142857142864"/>
    </joint>
    <joint joint_name="L_legJoint">
      <dof dofID="FLEX" position="0.17857142857142858"/>
    </joint>
    <joint joint_name="R_footJoint">
      <dof dofID="FLEX" position="0.8307692307692307"/>
    </joint>
    <joint joint_name="L_footJoint">
      <dof dofID="FLEX" position="0.7230769230769231"/>
    </joint>
    <joint joint_name="R_armJoint">
      <dof dofID="FLEX" position="0.26584218806472076"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="L_armJoint">
      <dof dofID="FLEX" position="0.18870326648073377"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="R_forearmJoint">
      <dof dofID="FLEX" position="0.16231402693746713"/>
    </joint>
    <joint joint_name="L_forearmJoint">
      <dof dofID="FLEX" position="0.11354804202805008"/>
    </joint>
    <joint joint_name="chestJoint">
      <dof dofID="TWIST" position="0.5404061017820885"/>
    </joint>
    <joint joint_name="bellyJoint">
      <dof dofID="ADDUCT" position="0.5235702260395516"/>
    </joint>
    <joint joint_name="headJoint">
      <dof dofID="FLEX" position="0.4818181818181818"/>
      <dof dofID="TWIST" position="0.4848477118317168"/>
    </joint>
  </frame>
  <frame time="0.55">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.13333333333333333"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.3733333333333334"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.21428571428571427"/>
    </joint>
    <joint joint_name="L_legJoint">
      <dof dofID="FLEX" position="0.028571428571428574"/>
    </joint>
    <joint joint_name="R_footJoint">
      <dof dofID="FLEX" position="0.6153846153846153"/>
    </joint>
    <joint joint_name="L_footJoint">
      <dof dofID="FLEX" position="0.6923076923076923"/>
    </joint>
    <joint joint_name="R_armJoint">
      <dof dofID="FLEX" position="0.2818181818181818"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="L_armJoint">
      <dof dofID="FLEX" position="0.17272727272727273"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="R_forearmJoint">
      <dof dofID="FLEX" position="0.17241379310344826"/>
    </joint>
    <joint joint_name="L_forearmJoint">
      <dof dofID="FLEX" position="0.10344827586206895"/>
    </joint>
    <joint joint_name="chestJoint">
      <dof dofID="TWIST" position="0.5571428571428572"/>
    </joint>
    <joint joint_name="bellyJoint">
      <dof dofID="ADDUCT" position="0.5"/>
    </joint>
    <joint joint_name="headJoint">
      <dof dofID="FLEX" position="0.4954545454545454"/>
      <dof dofID="TWIST" position="0.47857142857142854"/>
    </joint>
  </frame>
  <frame time="0.6875">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.16848051959094762"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.3381861470757191"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.3928571428571429"/>
    </joint>
    <joint joint_name="L_legJoint">
      <dof dofID="FLEX" position="0.10714285714285714"/>
    </joint>
    <joint joint_name="R_footJoint">
      <dof dofID="FLEX" position="0.46153846153846156"/>
    </joint>
    <joint joint_name="L_footJoint">
      <dof dofID="FLEX" position="0.6307692307692307"/>
    </joint>
    <joint joint_name="R_armJoint">
      <dof dofID="FLEX" position="0.26584218806472076"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="L_armJoint">
      <dof dofID="FLEX" position="0.18870326648073377"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="R_forearmJoint">
      <dof dofID="FLEX" position="0.16231402693746713"/>
    </joint>
    <joint joint_name="L_forearmJoint">
      <dof dofID="FLEX" position="0.11354804202805008"/>
    </joint>
    <joint joint_name="chestJoint">
      <dof dofID="TWIST" position="0.5404061017820885"/>
    </joint>
    <joint joint_name="bellyJoint">
      <dof dofID="ADDUCT" position="0.4764297739604484"/>
    </joint>
    <joint joint_name="headJoint">
      <dof dofID="FLEX" position="0.4818181818181818"/>
      <dof dofID="TWIST" position="0.4848477118317168"/>
    </joint>
  </frame>
  <frame time="0.8250000000000001">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.25333333333333335"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.25333333333333335"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.41428571428571437"/>
    </joint>
    <joint joint_name="L_legJoint">
      <dof dofID="FLEX" position="0.07142857142857142"/>
    </joint>
    <joint joint_name="R_footJoint">
      <dof dofID="FLEX" position="0.6923076923076923"/>
    </joint>
    <joint joint_name="L_footJoint">
      <dof dofID="FLEX" position="0.7538461538461538"/>
    </joint>
    <joint joint_name="R_armJoint">
      <dof dofID="FLEX" position="0.22727272727272727"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="L_armJoint">
      <dof dofID="FLEX" position="0.22727272727272727"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="R_forearmJoint">
      <dof dofID="FLEX" position="0.1379310344827586"/>
    </joint>
    <joint joint_name="L_forearmJoint">
      <dof dofID="FLEX" position="0.1379310344827586"/>
    </joint>
    <joint joint_name="chestJoint">
      <dof dofID="TWIST" position="0.5"/>
    </joint>
    <joint joint_name="bellyJoint">
      <dof dofID="ADDUCT" position="0.4666666666666667"/>
    </joint>
    <joint joint_name="headJoint">
      <dof dofID="FLEX" position="0.4681818181818182"/>
      <dof dofID="TWIST" position="0.5"/>
    </joint>
  </frame>
  <frame time="0.9625000000000001">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.33818614707571903"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.16848051959094765"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.17857142857142858"/>
    </joint>
    <joint joint_name="L_legJoint">
      <dof dofID="FLEX" position="0.042857142857142864"/>
    </joint>
    <joint joint_name="R_footJoint">
      <dof dofID="FLEX" position="0.7230769230769231"/>
    </joint>
    <joint joint_name="L_footJoint">
      <dof dofID="FLEX" position="0.8307692307692307"/>
    </joint>
    <joint joint_name="R_armJoint">
      <dof dofID="FLEX" position="0.18870326648073377"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="L_armJoint">
      <dof dofID="FLEX" position="0.26584218806472076"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="R_forearmJoint">
      <dof dofID="FLEX" position="0.11354804202805008"/>
    </joint>
    <joint joint_name="L_forearmJoint">
      <dof dofID="FLEX" position="0.16231402693746713"/>
    </joint>
    <joint joint_name="chestJoint">
      <dof dofID="TWIST" position="0.4595938982179115"/>
    </joint>
    <joint joint_name="bellyJoint">
      <dof dofID="ADDUCT" position="0.4764297739604484"/>
    </joint>
    <joint joint_name="headJoint">
      <dof dofID="FLEX" position="0.4818181818181818"/>
      <dof dofID="TWIST" position="0.5151522881682832"/>
    </joint>
  </frame>
  <frame time="1.1">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.3733333333333334"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.13333333333333333"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.028571428571428574"/>
    </joint>
    <joint joint_name="L_legJoint">
      <dof dofID="FLEX" position="0.21428571428571427"/>
    </joint>
    <joint joint_name="R_footJoint">
      <dof dofID="FLEX" position="0.6923076923076923"/>
    </joint>
    <joint joint_name="L_footJoint">
      <dof dofID="FLEX" position="0.6153846153846153"/>
    </joint>
    <joint joint_name="R_armJoint">
      <dof dofID="FLEX" position="0.17272727272727273"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="L_armJoint">
      <dof dofID="FLEX" position="0.2818181818181818"/>
      <dof dofID="ADDUCT" position="0.8250000000000001"/>
    </joint>
    <joint joint_name="R_forearmJoint">
      <dof dofID="FLEX" position="0.10344827586206895"/>
    </joint>
    <joint joint_name="L_forearmJoint">
      <dof dofID="FLEX" position="0.17241379310344826"/>
    </joint>
    <joint joint_name="chestJoint">
      <dof dofID="TWIST" position="0.44285714285714284"/>
    </joint>
    <joint joint_name="bellyJoint">
      <dof dofID="ADDUCT" position="0.5"/>
    </joint>
    <joint joint_name="headJoint">
      <dof dofID="FLEX" position="0.4954545454545454"/>
      <dof dofID="TWIST" position="0.5214285714285715"/>
    </joint>
  </frame>
</action>
