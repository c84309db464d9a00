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
    <root y="0.001265933"/>
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.3133333333333334"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.14"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.05"/>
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
    <root y="-0.014208234" z="0.040598862"/>
  </frame>
  <frame time="0.05">
    <root y="-0.012820378" z="0.060237372"/>
  </frame>
  <frame time="0.075">
    <root y="-0.010731635" z="0.097280938"/>
  </frame>
  <frame time="0.1">
    <root y="-0.005263999" z="0.140880899"/>
  </frame>
  <frame time="0.125">
    <root y="0.007430667" z="0.179478853"/>
  </frame>
  <frame time="0.1375">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.2879492543695008"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.16538407896383253"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.10714285714285714"/>
    </joint>
    <joint joint_name="L_legJoint">
      <dof dofID="FLEX" position="0.42857142857142855"/>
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
    <root y="0.012758706" z="0.202895032"/>
  </frame>
  <frame time="0.175">
    <root y="0.014276093" z="0.220683496"/>
  </frame>
  <frame time="0.2">
    <root y="0.013567785" z="0.236406083"/>
  </frame>
  <frame time="0.225">
    <root y="0.011564965" z="0.251339969"/>
  </frame>
  <frame time="0.25">
    <root y="0.009252897" z="0.266679973"/>
  </frame>
  <frame time="0.275">
    <root y="0.007709222" z="0.283503087"/>
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.22666666666666668"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.22666666666666668"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.07142857142857142"/>
    </joint>
    <joint joint_name="L_legJoint">
      <dof dofID="FLEX" position="0.44285714285714284"/>
    </joint>
    <joint joint_name="R_footJoint">
      <dof dofID="FLEX" position="0.7538461538461538"/>
    </joint>
    <joint joint_name="L_footJoint">
      <dof dofID="FLEX" position="0.8461538461538461"/>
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
    <root y="0.005651827" z="0.299246387"/>
  </frame>
  <frame time="0.325">
    <root y="0.002128489" z="0.312851675"/>
  </frame>
  <frame time="0.35">
    <root y="0.002376307" z="0.327452598"/>
  </frame>
  <frame time="0.375">
    <root y="0.001055945" z="0.346136515"/>
  </frame>
  <frame time="0.4">
    <root y="-0.000738784" z="0.37199318"/>
  </frame>
  <frame time="0.4125">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.16538407896383256"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.2879492543695008"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.042857142857142864"/>
    </joint>
    <joint joint_name="L_legJoint">
      <dof dofID="FLEX" position="0.41428571428571437"/>
    </joint>
    <joint joint_name="R_footJoint">
      <dof dofID="FLEX" position="0.8307692307692307"/>
    </joint>
    <joint joint_name="L_footJoint">
      <dof dofID="FLEX" position="0.8769230769230769"/>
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
    <root y="0.005310548" z="0.408688103"/>
  </frame>
  <frame time="0.45">
    <root y="0.01359765" z="0.458705012"/>
  </frame>
  <frame time="0.475">
    <root y="0.019778779" z="0.518365376"/>
  </frame>
  <frame time="0.5">
    <root y="0.020356334" z="0.583173681"/>
  </frame>
  <frame time="0.525">
    <root y="0.013835513" z="0.647149176"/>
  </frame>
  <frame time="0.55">
    <root y="0.001265933" z="0.703368306"/>
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.14"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.3133333333333334"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.21428571428571427"/>
    </joint>
    <joint joint_name="L_legJoint">
      <dof dofID="FLEX" position="0.05"/>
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
    <root y="-0.014208234" z="0.743967168"/>
  </frame>
  <frame time="0.6">
    <root y="-0.012820378" z="0.763605677"/>
  </frame>
  <frame time="0.625">
    <root y="-0.010731635" z="0.800649244"/>
  </frame>
  <frame time="0.65">
    <root y="-0.005263999" z="0.844249205"/>
  </frame>
  <frame time="0.675">
    <root y="0.007430667" z="0.882847159"/>
  </frame>
  <frame time="0.6875">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.16538407896383253"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.2879492543695008"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.42857142857142855"/>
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
    <root y="0.012758706" z="0.906263338"/>
  </frame>
  <frame time="0.725">
    <root y="0.014276093" z="0.924051802"/>
  </frame>
  <frame time="0.75">
    <root y="0.013567785" z="0.939774389"/>
  </frame>
  <frame time="0.775">
    <root y="0.011564965" z="0.954708275"/>
  </frame>
  <frame time="0.8">
    <root y="0.009252897" z="0.970048279"/>
  </frame>
  <frame time="0.825">
    <root y="0.007709222" z="0.986871393"/>
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.22666666666666668"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.22666666666666668"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.44285714285714284"/>
    </joint>
    <joint joint_name="L_legJoint">
      <dof dofID="FLEX" position="0.07142857142857142"/>
    </joint>
    <joint joint_name="R_footJoint">
      <dof dofID="FLEX" position="0.8461538461538461"/>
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
    <root y="0.005651827" z="1.002614693"/>
  </frame>
  <frame time="0.875">
    <root y="0.002128489" z="1.016219981"/>
  </frame>
  <frame time="0.9">
    <root y="0.002376307" z="1.030820904"/>
  </frame>
  <frame time="0.925">
    <root y="0.001055945" z="1.049504821"/>
  </frame>
  <frame time="0.95">
    <root y="-0.000738784" z="1.075361486"/>
  </frame>
  <frame time="0.9625">
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.2879492543695008"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.16538407896383256"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.41428571428571437"/>
    </joint>
    <joint joint_name="L_legJoint">
      <dof dofID="FLEX" position="0.042857142857142864"/>
    </joint>
    <joint joint_name="R_footJoint">
      <dof dofID="FLEX" position="0.8769230769230769"/>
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
    <root y="0.005310548" z="1.112056409"/>
  </frame>
  <frame time="1">
    <root y="0.01359765" z="1.162073318"/>
  </frame>
  <frame time="1.025">
    <root y="0.019778779" z="1.221733682"/>
  </frame>
  <frame time="1.05">
    <root y="0.020356334" z="1.286541987"/>
  </frame>
  <frame time="1.075">
    <root y="0.013835513" z="1.350517482"/>
  </frame>
  <frame time="1.1">
    <root y="0.001265933" z="1.406736612"/>
    <joint joint_name="R_thighJoint">
      <dof dofID="FLEX" position="0.3133333333333334"/>
    </joint>
    <joint joint_name="L_thighJoint">
      <dof dofID="FLEX" position="0.14"/>
    </joint>
    <joint joint_name="R_legJoint">
      <dof dofID="FLEX" position="0.05"/>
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
