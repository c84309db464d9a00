<?xml version="1.0"?>
<!DOCTYPE scene SYSTEM "vpatScene.dtd">
<!-- every element of the V-ART scene format, with the anatomical extensions -->
<scene description="all kinds">
  <camera description="main" type="perspective">
    <position x="0" y="3" z="12"/>
    <target x="0" y="3" z="0"/>
    <up_vector x="0" y="1" z="0"/>
  </camera>
  <node>
    <transform description="place">
      <matrix m00="1" m01="0" m02="0" m03="0" m10="0" m11="1" m12="0" m13="0"
              m20="0" m21="0" m22="1" m23="0" m30="2.0000" m31="0" m32="-1" m33="1"/>
    </transform>
    <node>
      <meshobject filename="parts.obj" type = "obj" description="base"/>
    </node>
    <node>
      <joint description="arm1Joint" type="uniaxial">
        <dof description="turn">
          <position x="0" y="0.2" z="0"/>
          <axis x="0" y="2" z="0"/>
          <range min="-3.1416" max="3.1416"/>
        </dof>
      </joint>
      <node>
        <meshobject filename="parts.obj" type="obj" description="arm">
          <material r="255" g="0" b="0"/>
        </meshobject>
      </node>
      <node>
        <joint description="arm2Joint" type="biaxial">
          <dof description="bend">
            <position x="0" y="6" z="0"/>
            <axis x="1" y="0" z="0"/>
            <range min="-1.5" max="1.5" rest="0.5"/>
            <comfort_range min="-1" max="1"/>
            <evoluta>
              <ponto1 x="0" y="0" z="0"/>
              <ponto2 x="0" y="0.01" z="0"/>
              <ponto3 x="0" y="0.02" z="0.01"/>
              <ponto4 x="0" y="0.03" z="0.02"/>
            </evoluta>
          </dof>
          <dof description="side">
            <position x="0" y="6" z="0"/>
            <axis x="0" y="0" z="1"/>
            <range min="-1" max="1" rest="0.5"/>
            <modifier>
              <relation dof="FLEX"/>
              <point x="0" y="-0.2"/><point x="0.3" y="-0.8"/><point x="0.7" y="-0.8"/><point x="1" y="-0.2"/>
              <point x="0" y="0.2"/><point x="0.3" y="0.8"/><point x="0.7" y="0.8"/><point x="1" y="0.2"/>
            </modifier>
          </dof>
        </joint>
        <node>
          <meshobject filename="parts.obj" type="obj" description="tip"/>
        </node>
        <node>
          <joint description="wristJoint" type="poliaxial">
            <dof description="a"><position x="0" y="6.5" z="0"/><axis x="1" y="0" z="0"/><range min="-1" max="1"/></dof>
            <dof description="b"><position x="0" y="6.5" z="0"/><axis x="0" y="0" z="1"/><range min="-1" max="1"/></dof>
            <dof description="c"><position x="0" y="6.5" z="0"/><axis x="0" y="1" z="0"/><range min="-1" max="1"/></dof>
          </joint>
          <node>
            <transform description="up"><translation x="0" y="6.6" z="0"/></transform>
            <node>
              <transform description="big"><scale x="2" y="2" z="2"/></transform>
              <node><sphere description="ball"><radius value="0.1"/><material r="10" g="200" b="30"/></sphere></node>
            </node>
            <node>
              <transform description="tilt"><rotation axis="z" radians="0.5"/></transform>
              <node><cylinder description="rod"><radius value="0.05"/><height value="0.4"/><material r="90" g="90" b="90"/></cylinder></node>
            </node>
          </node>
        </node>
      </node>
    </node>
  </node>
  <node>
    <bezier description="path">
      <ponto1 x="0" y="0" z="0"/><ponto2 x="1" y="1" z="0"/><ponto3 x="2" y="1" z="0"/><ponto4 x="3" y="0" z="0"/>
    </bezier>
  </node>
  <node>
    <directionallight description="sun">
      <intensity value="0.8"/><ambientIntensity value="0.2"/>
      <color red="1" green="1" blue="0.9" alpha="1"/><enabled value="true"/><position x="1" y="2" z="3"/>
    </directionallight>
  </node>
  <node>
    <pointlight description="bulb">
      <intensity value="1"/><ambientIntensity value="0"/>
      <color red="1" green="0.8" blue="0.6" alpha="1"/><enabled value="false"/><position x="0" y="4" z="2"/>
      <attenuation x="1" y="0.1" z="0.01"/>
    </pointlight>
  </node>
  <node>
    <spotlight description="spot">
      <intensity value="1"/><ambientIntensity value="0.1"/>
      <color red="1" green="1" blue="1" alpha="1"/><enabled value="true"/><position x="0" y="8" z="0"/>
      <attenuation x="1" y="0" z="0"/><beam_Width value="0.3"/><cut_Off_Angle value="0.6"/>
    </spotlight>
  </node>
</scene>
