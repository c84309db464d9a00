<?xml version='1.0' encoding='UTF-8'?>
<!-- The built-in walk (varteng.walk_action()) as a keyframe file: 1.1 s a cycle, periodic
     Catmull-Rom, markers at each heel strike, and a root channel (<root>: metres, degrees) that
     carries the body forward 1.41 m a cycle, its pelvis bobbing. Edit it and play it with
     `varteng play`. -->
<action action_name="walk" speed="1" cycle="true" numframes="137" duration="1.1">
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
  <frame time="0.008333">
    <root y="-0.004020796" z="0.016661748"/>
  </frame>
  <frame time="0.016667">
    <root y="-0.010177724" z="0.031834791"/>
  </frame>
  <frame time="0.025">
    <root y="-0.014208234" z="0.040598862"/>
  </frame>
  <frame time="0.033333">
    <root y="-0.014028321" z="0.045140066"/>
  </frame>
  <frame time="0.041667">
    <root y="-0.013525809" z="0.0514544"/>
  </frame>
  <frame time="0.05">
    <root y="-0.012820378" z="0.060237372"/>
  </frame>
  <frame time="0.058333">
    <root y="-0.012041873" z="0.071102018"/>
  </frame>
  <frame time="0.066667">
    <root y="-0.011312322" z="0.083601157"/>
  </frame>
  <frame time="0.075">
    <root y="-0.010731635" z="0.097280938"/>
  </frame>
  <frame time="0.083333">
    <root y="-0.010367028" z="0.111678644"/>
  </frame>
  <frame time="0.091667">
    <root y="-0.010246204" z="0.126337197"/>
  </frame>
  <frame time="0.1">
    <root y="-0.005263999" z="0.140880899"/>
  </frame>
  <frame time="0.108333">
    <root y="-0.000245158" z="0.15491644"/>
  </frame>
  <frame time="0.116667">
    <root y="0.004012259" z="0.167952262"/>
  </frame>
  <frame time="0.125">
    <root y="0.007430667" z="0.179478853"/>
  </frame>
  <frame time="0.133333">
    <root y="0.009951067" z="0.188989683"/>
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
  <frame time="0.141667">
    <root y="0.011589232" z="0.196287874"/>
  </frame>
  <frame time="0.15">
    <root y="0.012758706" z="0.202895032"/>
  </frame>
  <frame time="0.158333">
    <root y="0.013570567" z="0.209133216"/>
  </frame>
  <frame time="0.166667">
    <root y="0.014064148" z="0.215047136"/>
  </frame>
  <frame time="0.175">
    <root y="0.014276093" z="0.220683496"/>
  </frame>
  <frame time="0.183333">
    <root y="0.01424133" z="0.226090086"/>
  </frame>
  <frame time="0.191667">
    <root y="0.013993922" z="0.231315015"/>
  </frame>
  <frame time="0.2">
    <root y="0.013567785" z="0.236406083"/>
  </frame>
  <frame time="0.208333">
    <root y="0.012997258" z="0.241410288"/>
  </frame>
  <frame time="0.216667">
    <root y="0.012317538" z="0.246373452"/>
  </frame>
  <frame time="0.225">
    <root y="0.011564965" z="0.251339969"/>
  </frame>
  <frame time="0.233333">
    <root y="0.010777171" z="0.256352669"/>
  </frame>
  <frame time="0.241667">
    <root y="0.009993101" z="0.261452775"/>
  </frame>
  <frame time="0.25">
    <root y="0.009252897" z="0.266679973"/>
  </frame>
  <frame time="0.258333">
    <root y="0.00859767" z="0.272072595"/>
  </frame>
  <frame time="0.266667">
    <root y="0.00806915" z="0.277667989"/>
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
  <frame time="0.283333">
    <root y="0.007285802" z="0.289189584"/>
  </frame>
  <frame time="0.291667">
    <root y="0.006580008" z="0.294396449"/>
  </frame>
  <frame time="0.3">
    <root y="0.005651827" z="0.299246387"/>
  </frame>
  <frame time="0.308333">
    <root y="0.004560525" z="0.303860558"/>
  </frame>
  <frame time="0.316667">
    <root y="0.003365799" z="0.308357291"/>
  </frame>
  <frame time="0.325">
    <root y="0.002128489" z="0.312851675"/>
  </frame>
  <frame time="0.333333">
    <root y="0.002277193" z="0.317456742"/>
  </frame>
  <frame time="0.341667">
    <root y="0.002402029" z="0.322285583"/>
  </frame>
  <frame time="0.35">
    <root y="0.002376307" z="0.327452598"/>
  </frame>
  <frame time="0.358333">
    <root y="0.002167166" z="0.333073244"/>
  </frame>
  <frame time="0.366667">
    <root y="0.00173988" z="0.339263039"/>
  </frame>
  <frame time="0.375">
    <root y="0.001055945" z="0.346136515"/>
  </frame>
  <frame time="0.383333">
    <root y="7.0741e-05" z="0.353806532"/>
  </frame>
  <frame time="0.391667">
    <root y="-0.001269214" z="0.362385477"/>
  </frame>
  <frame time="0.4">
    <root y="-0.000738784" z="0.37199318"/>
  </frame>
  <frame time="0.408333">
    <root y="0.000820878" z="0.382771357"/>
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
  <frame time="0.416667">
    <root y="0.00285145" z="0.394915368"/>
  </frame>
  <frame time="0.425">
    <root y="0.005310548" z="0.408688103"/>
  </frame>
  <frame time="0.433333">
    <root y="0.008037158" z="0.424004249"/>
  </frame>
  <frame time="0.441667">
    <root y="0.010856722" z="0.440726932"/>
  </frame>
  <frame time="0.45">
    <root y="0.01359765" z="0.458705012"/>
  </frame>
  <frame time="0.458333">
    <root y="0.01609618" z="0.477759614"/>
  </frame>
  <frame time="0.466667">
    <root y="0.018201175" z="0.497697532"/>
  </frame>
  <frame time="0.475">
    <root y="0.019778779" z="0.518365376"/>
  </frame>
  <frame time="0.483333">
    <root y="0.020716789" z="0.539637153"/>
  </frame>
  <frame time="0.491667">
    <root y="0.020928568" z="0.561323909"/>
  </frame>
  <frame time="0.5">
    <root y="0.020356334" z="0.583173681"/>
  </frame>
  <frame time="0.508333">
    <root y="0.018973627" z="0.604928246"/>
  </frame>
  <frame time="0.516667">
    <root y="0.016786814" z="0.62633699"/>
  </frame>
  <frame time="0.525">
    <root y="0.013835513" z="0.647149176"/>
  </frame>
  <frame time="0.533333">
    <root y="0.010191858" z="0.667109689"/>
  </frame>
  <frame time="0.541667">
    <root y="0.005958578" z="0.685952232"/>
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
  <frame time="0.558333">
    <root y="-0.004020796" z="0.720030054"/>
  </frame>
  <frame time="0.566667">
    <root y="-0.010177724" z="0.735203097"/>
  </frame>
  <frame time="0.575">
    <root y="-0.014208234" z="0.743967168"/>
  </frame>
  <frame time="0.583333">
    <root y="-0.014028321" z="0.748508372"/>
  </frame>
  <frame time="0.591667">
    <root y="-0.013525809" z="0.754822706"/>
  </frame>
  <frame time="0.6">
    <root y="-0.012820378" z="0.763605677"/>
  </frame>
  <frame time="0.608333">
    <root y="-0.012041873" z="0.774470324"/>
  </frame>
  <frame time="0.616667">
    <root y="-0.011312322" z="0.786969463"/>
  </frame>
  <frame time="0.625">
    <root y="-0.010731635" z="0.800649244"/>
  </frame>
  <frame time="0.633333">
    <root y="-0.010367028" z="0.81504695"/>
  </frame>
  <frame time="0.641667">
    <root y="-0.010246204" z="0.829705503"/>
  </frame>
  <frame time="0.65">
    <root y="-0.005263999" z="0.844249205"/>
  </frame>
  <frame time="0.658333">
    <root y="-0.000245158" z="0.858284746"/>
  </frame>
  <frame time="0.666667">
    <root y="0.004012259" z="0.871320568"/>
  </frame>
  <frame time="0.675">
    <root y="0.007430667" z="0.882847159"/>
  </frame>
  <frame time="0.683333">
    <root y="0.009951067" z="0.892357989"/>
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
  <frame time="0.691667">
    <root y="0.011589232" z="0.89965618"/>
  </frame>
  <frame time="0.7">
    <root y="0.012758706" z="0.906263338"/>
  </frame>
  <frame time="0.708333">
    <root y="0.013570567" z="0.912501522"/>
  </frame>
  <frame time="0.716667">
    <root y="0.014064148" z="0.918415442"/>
  </frame>
  <frame time="0.725">
    <root y="0.014276093" z="0.924051802"/>
  </frame>
  <frame time="0.733333">
    <root y="0.01424133" z="0.929458392"/>
  </frame>
  <frame time="0.741667">
    <root y="0.013993922" z="0.934683321"/>
  </frame>
  <frame time="0.75">
    <root y="0.013567785" z="0.939774389"/>
  </frame>
  <frame time="0.758333">
    <root y="0.012997258" z="0.944778594"/>
  </frame>
  <frame time="0.766667">
    <root y="0.012317538" z="0.949741758"/>
  </frame>
  <frame time="0.775">
    <root y="0.011564965" z="0.954708275"/>
  </frame>
  <frame time="0.783333">
    <root y="0.010777171" z="0.959720975"/>
  </frame>
  <frame time="0.791667">
    <root y="0.009993101" z="0.964821081"/>
  </frame>
  <frame time="0.8">
    <root y="0.009252897" z="0.970048279"/>
  </frame>
  <frame time="0.808333">
    <root y="0.00859767" z="0.975440901"/>
  </frame>
  <frame time="0.816667">
    <root y="0.00806915" z="0.981036295"/>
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
  <frame time="0.833333">
    <root y="0.007285802" z="0.99255789"/>
  </frame>
  <frame time="0.841667">
    <root y="0.006580008" z="0.997764754"/>
  </frame>
  <frame time="0.85">
    <root y="0.005651827" z="1.002614693"/>
  </frame>
  <frame time="0.858333">
    <root y="0.004560525" z="1.007228864"/>
  </frame>
  <frame time="0.866667">
    <root y="0.003365799" z="1.011725597"/>
  </frame>
  <frame time="0.875">
    <root y="0.002128489" z="1.016219981"/>
  </frame>
  <frame time="0.883333">
    <root y="0.002277193" z="1.020825048"/>
  </frame>
  <frame time="0.891667">
    <root y="0.002402029" z="1.025653889"/>
  </frame>
  <frame time="0.9">
    <root y="0.002376307" z="1.030820904"/>
  </frame>
  <frame time="0.908333">
    <root y="0.002167166" z="1.03644155"/>
  </frame>
  <frame time="0.916667">
    <root y="0.00173988" z="1.042631345"/>
  </frame>
  <frame time="0.925">
    <root y="0.001055945" z="1.049504821"/>
  </frame>
  <frame time="0.933333">
    <root y="7.0741e-05" z="1.057174838"/>
  </frame>
  <frame time="0.941667">
    <root y="-0.001269214" z="1.065753783"/>
  </frame>
  <frame time="0.95">
    <root y="-0.000738784" z="1.075361486"/>
  </frame>
  <frame time="0.958333">
    <root y="0.000820878" z="1.086139663"/>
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
  <frame time="0.966667">
    <root y="0.00285145" z="1.098283674"/>
  </frame>
  <frame time="0.975">
    <root y="0.005310548" z="1.112056409"/>
  </frame>
  <frame time="0.983333">
    <root y="0.008037158" z="1.127372555"/>
  </frame>
  <frame time="0.991667">
    <root y="0.010856722" z="1.144095238"/>
  </frame>
  <frame time="1">
    <root y="0.01359765" z="1.162073318"/>
  </frame>
  <frame time="1.008333">
    <root y="0.01609618" z="1.18112792"/>
  </frame>
  <frame time="1.016667">
    <root y="0.018201175" z="1.201065838"/>
  </frame>
  <frame time="1.025">
    <root y="0.019778779" z="1.221733682"/>
  </frame>
  <frame time="1.033333">
    <root y="0.020716789" z="1.243005459"/>
  </frame>
  <frame time="1.041667">
    <root y="0.020928568" z="1.264692215"/>
  </frame>
  <frame time="1.05">
    <root y="0.020356334" z="1.286541987"/>
  </frame>
  <frame time="1.058333">
    <root y="0.018973627" z="1.308296552"/>
  </frame>
  <frame time="1.066667">
    <root y="0.016786814" z="1.329705296"/>
  </frame>
  <frame time="1.075">
    <root y="0.013835513" z="1.350517482"/>
  </frame>
  <frame time="1.083333">
    <root y="0.010191858" z="1.370477995"/>
  </frame>
  <frame time="1.091667">
    <root y="0.005958578" z="1.389320538"/>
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
