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
    <root y="-0.01971322174035675"/>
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
    <root y="-0.03796076859178538" z="0.04470792348847112"/>
  </frame>
  <frame time="0.05">
    <root y="-0.0595072462769789" z="0.08469006023631284"/>
  </frame>
  <frame time="0.07500000000000001">
    <root y="-0.05018965107866985" z="0.12829984417762688"/>
  </frame>
  <frame time="0.1">
    <root x="-5.1657731668175647e-23" y="-0.039597320039367015" z="0.17790432304390802"/>
  </frame>
  <frame time="0.125">
    <root x="-5.165780047725322e-23" y="-0.031582150122369854" z="0.22409350036161385"/>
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
  <frame time="0.15000000000000002">
    <root x="-5.165780047725322e-23" y="-0.025050878482794137" z="0.25980398240023317"/>
  </frame>
  <frame time="0.17500000000000002">
    <root x="-5.165780047725322e-23" y="-0.018157280582516682" z="0.29237683767380895"/>
  </frame>
  <frame time="0.2">
    <root x="-5.165780047725322e-23" y="-0.011265480936999164" z="0.32428685228147447"/>
  </frame>
  <frame time="0.225">
    <root x="-5.165780047725322e-23" y="-0.005091702101601213" z="0.3562062487858781"/>
  </frame>
  <frame time="0.25">
    <root x="-5.165780047725322e-23" y="-0.0003081559738751932" z="0.3887327067353009"/>
  </frame>
  <frame time="0.275">
    <root x="-5.027366777311188e-23" y="0.0025121511707114977" z="0.42240909619463834"/>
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
  <frame time="0.30000000000000004">
    <root x="1.5659586725363098e-21" y="0.003996699054262725" z="0.4554314007061473"/>
  </frame>
  <frame time="0.325">
    <root x="1.5659586725363098e-21" y="0.004635090484422633" z="0.48074750324001225"/>
  </frame>
  <frame time="0.35000000000000003">
    <root x="1.5659586725363098e-21" y="0.010494195012920602" z="0.41420461772675854"/>
  </frame>
  <frame time="0.375">
    <root x="1.5659586725363098e-21" y="0.004353671189197494" z="0.32319345337755184"/>
  </frame>
  <frame time="0.4">
    <root x="1.5659586725363098e-21" y="0.0004450820652038695" z="0.3296928729224802"/>
  </frame>
  <frame time="0.41250000000000003">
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
  <frame time="0.42500000000000004">
    <root x="1.562053691859154e-21" y="0.005704602304586578" z="0.3786678459258998"/>
  </frame>
  <frame time="0.45">
    <root x="1.562053691859154e-21" y="0.011528757899696582" z="0.44058708926247797"/>
  </frame>
  <frame time="0.47500000000000003">
    <root x="1.5668136406696066e-21" y="0.013383847452695937" z="0.511074814054359"/>
  </frame>
  <frame time="0.5">
    <root x="1.3879354603605126e-17" y="0.008327466633257272" z="0.5836122469352489"/>
  </frame>
  <frame time="0.525">
    <root x="1.5668022132817027e-21" y="-0.003724314878248189" z="0.6507873900434594"/>
  </frame>
  <frame time="0.55">
    <root x="1.5668022132817027e-21" y="-0.01971322174035675" z="0.7051679533496497"/>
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
  <frame time="0.5750000000000001">
    <root x="1.5668022132817027e-21" y="-0.037960768591785383" z="0.7498758768381206"/>
  </frame>
  <frame time="0.6000000000000001">
    <root x="1.5668022132817027e-21" y="-0.05950724627697898" z="0.7898580135859627"/>
  </frame>
  <frame time="0.625">
    <root x="1.5668022132817027e-21" y="-0.05018965107866986" z="0.8334677975272765"/>
  </frame>
  <frame time="0.65">
    <root x="1.61845994494988e-21" y="-0.03959732003936705" z="0.8830722763935579"/>
  </frame>
  <frame time="0.675">
    <root x="1.6184600137589575e-21" y="-0.03158215012236986" z="0.9292614537112638"/>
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
  <frame time="0.7000000000000001">
    <root x="1.6184600137589575e-21" y="-0.025050878482794112" z="0.9649719357498832"/>
  </frame>
  <frame time="0.7250000000000001">
    <root x="1.6184600137589575e-21" y="-0.018157280582516658" z="0.9975447910234588"/>
  </frame>
  <frame time="0.75">
    <root x="1.6184600137589575e-21" y="-0.01126548093699916" z="1.029454805631124"/>
  </frame>
  <frame time="0.775">
    <root x="1.6184600137589575e-21" y="-0.005091702101601213" z="1.061374202135528"/>
  </frame>
  <frame time="0.8">
    <root x="1.6184600137589575e-21" y="-0.0003081559738751733" z="1.0939006600849508"/>
  </frame>
  <frame time="0.8250000000000001">
    <root x="1.6170758810548163e-21" y="0.002512151170711421" z="1.1275770495442883"/>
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
  <frame time="0.8500000000000001">
    <root x="8.435407454071801e-25" y="0.003996699054262729" z="1.160599354055797"/>
  </frame>
  <frame time="0.875">
    <root x="8.435407454071801e-25" y="0.004635090484422654" z="1.185915456589662"/>
  </frame>
  <frame time="0.9">
    <root x="8.435407454071801e-25" y="0.010494195012920648" z="1.1193725710764089"/>
  </frame>
  <frame time="0.925">
    <root x="8.435407454071801e-25" y="0.004353671189197557" z="1.0283614067272022"/>
  </frame>
  <frame time="0.9500000000000001">
    <root x="8.435407454071801e-25" y="0.0004450820652038493" z="1.0348608262721306"/>
  </frame>
  <frame time="0.9625000000000001">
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
  <frame time="0.9750000000000001">
    <root x="4.748521422563439e-24" y="0.005704602304586543" z="1.0838357992755498"/>
  </frame>
  <frame time="1">
    <root x="4.748521422563439e-24" y="0.011528757899696686" z="1.1457550426121275"/>
  </frame>
  <frame time="1.0250000000000001">
    <root x="-1.142738788941925e-26" y="0.013383847452695961" z="1.216242767404009"/>
  </frame>
  <frame time="1.05">
    <root x="-1.3877787801391846e-17" y="0.008327466633257258" z="1.2887802002848985"/>
  </frame>
  <frame time="1.075">
    <root x="-1.5407439555097887e-33" y="-0.003724314878248078" z="1.3559553433931086"/>
  </frame>
  <frame time="1.1">
    <root x="-1.5407439555097887e-33" y="-0.01971322174035675" z="1.4103359066992993"/>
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
