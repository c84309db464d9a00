<?xml version='1.0' encoding='UTF-8'?>
<!-- The built-in walk (varteng.walk_action()) as a keyframe file: 1.1 s a cycle, periodic
     Catmull-Rom, markers at each heel strike, and a root channel (<root>: metres, degrees) that
     carries the body forward 1.41 m a cycle, its pelvis bobbing. Edit it and play it with
     `varteng play`. -->
<action action_name="walk" speed="1" cycle="true" numframes="49" duration="1.1">
  <interpolation type="catmull-rom"/>
  <marker name="right_heel_strike" time="0"/>
  <marker name="left_heel_strike" time="0.55"/>
  <frame time="0">
    <root y="-0.019713222"/>
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.3933333333333333"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.11333333333333334"/>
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
  <frame time="0.025">
    <root y="-0.037960769" z="0.044707923"/>
  </frame>
  <frame time="0.05">
    <root y="-0.059507246" z="0.08469006"/>
  </frame>
  <frame time="0.075">
    <root y="-0.050189651" z="0.128299844"/>
  </frame>
  <frame time="0.1">
    <root y="-0.03959732" z="0.177904323"/>
  </frame>
  <frame time="0.125">
    <root y="-0.03158215" z="0.2240935"/>
  </frame>
  <frame time="0.1375">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.35232828269945005"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.15433838396721666"/>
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
  <frame time="0.15">
    <root y="-0.025050878" z="0.259803982"/>
  </frame>
  <frame time="0.175">
    <root y="-0.018157281" z="0.292376838"/>
  </frame>
  <frame time="0.2">
    <root y="-0.011265481" z="0.324286852"/>
  </frame>
  <frame time="0.225">
    <root y="-0.005091702" z="0.356206249"/>
  </frame>
  <frame time="0.25">
    <root y="-0.000308156" z="0.388732707"/>
  </frame>
  <frame time="0.275">
    <root y="0.002512151" z="0.422409096"/>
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
  <frame time="0.3">
    <root y="0.003996699" z="0.455431401"/>
  </frame>
  <frame time="0.325">
    <root y="0.00463509" z="0.480747503"/>
  </frame>
  <frame time="0.35">
    <root y="0.010494195" z="0.414204618"/>
  </frame>
  <frame time="0.375">
    <root y="0.004353671" z="0.323193453"/>
  </frame>
  <frame time="0.4">
    <root y="0.000445082" z="0.329692873"/>
  </frame>
  <frame time="0.4125">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.1543383839672167"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.35232828269945"/>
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
  <frame time="0.425">
    <root y="0.005704602" z="0.378667846"/>
  </frame>
  <frame time="0.45">
    <root y="0.011528758" z="0.440587089"/>
  </frame>
  <frame time="0.475">
    <root y="0.013383847" z="0.511074814"/>
  </frame>
  <frame time="0.5">
    <root y="0.008327467" z="0.583612247"/>
  </frame>
  <frame time="0.525">
    <root y="-0.003724315" z="0.65078739"/>
  </frame>
  <frame time="0.55">
    <root y="-0.019713222" z="0.705167953"/>
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.11333333333333334"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.3933333333333333"/>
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
  <frame time="0.575">
    <root y="-0.037960769" z="0.749875877"/>
  </frame>
  <frame time="0.6">
    <root y="-0.059507246" z="0.789858014"/>
  </frame>
  <frame time="0.625">
    <root y="-0.050189651" z="0.833467798"/>
  </frame>
  <frame time="0.65">
    <root y="-0.03959732" z="0.883072276"/>
  </frame>
  <frame time="0.675">
    <root y="-0.03158215" z="0.929261454"/>
  </frame>
  <frame time="0.6875">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.15433838396721666"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.35232828269945005"/>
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
  <frame time="0.7">
    <root y="-0.025050878" z="0.964971936"/>
  </frame>
  <frame time="0.725">
    <root y="-0.018157281" z="0.997544791"/>
  </frame>
  <frame time="0.75">
    <root y="-0.011265481" z="1.029454806"/>
  </frame>
  <frame time="0.775">
    <root y="-0.005091702" z="1.061374202"/>
  </frame>
  <frame time="0.8">
    <root y="-0.000308156" z="1.09390066"/>
  </frame>
  <frame time="0.825">
    <root y="0.002512151" z="1.12757705"/>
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
  <frame time="0.85">
    <root y="0.003996699" z="1.160599354"/>
  </frame>
  <frame time="0.875">
    <root y="0.00463509" z="1.185915457"/>
  </frame>
  <frame time="0.9">
    <root y="0.010494195" z="1.119372571"/>
  </frame>
  <frame time="0.925">
    <root y="0.004353671" z="1.028361407"/>
  </frame>
  <frame time="0.95">
    <root y="0.000445082" z="1.034860826"/>
  </frame>
  <frame time="0.9625">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.35232828269945"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.1543383839672167"/>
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
  <frame time="0.975">
    <root y="0.005704602" z="1.083835799"/>
  </frame>
  <frame time="1">
    <root y="0.011528758" z="1.145755043"/>
  </frame>
  <frame time="1.025">
    <root y="0.013383847" z="1.216242767"/>
  </frame>
  <frame time="1.05">
    <root y="0.008327467" z="1.2887802"/>
  </frame>
  <frame time="1.075">
    <root y="-0.003724315" z="1.355955343"/>
  </frame>
  <frame time="1.1">
    <root y="-0.019713222" z="1.410335907"/>
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.3933333333333333"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.11333333333333334"/>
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
