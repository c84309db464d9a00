<?xml version="1.0" encoding="UTF-8"?>
<!-- A robot arm in V-ART's scene format: a placing transform written as V-ART's column-major
     matrix (m30 m31 m32 are the translation), OBJ objects by name from one file, V-ART
     primitives, and joints of all three types (the wrist uses V-ART's own spelling "poliaxial").
     Geometry is modelled in the zero pose; pivots come from the DOF positions. Metres, Y up. -->
<scene description="robot arm">
  <camera description="side" type="perspective">
    <position x="1.45" y="1.15" z="1.85"/>
    <target x="0.15" y="0.65" z="0"/>
    <up_vector x="0" y="1" z="0"/>
  </camera>
  <node>
    <directionallight description="key">
      <intensity value="0.8"/>
      <ambientIntensity value="0.25"/>
      <color red="1" green="0.97" blue="0.92" alpha="1"/>
      <enabled value="true"/>
      <position x="0.6" y="1" z="0.8"/>
    </directionallight>
  </node>
  <node>
    <pointlight description="fill">
      <intensity value="0.3"/>
      <ambientIntensity value="0"/>
      <color red="0.7" green="0.8" blue="1" alpha="1"/>
      <enabled value="true"/>
      <position x="-2" y="1.5" z="1"/>
      <attenuation x="1" y="0" z="0"/>
    </pointlight>
  </node>
  <node>
    <!-- rotate 30 degrees about Y and move 0.15 m along +X: columns are (m00 m01 m02 m03) … -->
    <transform description="mount">
      <matrix m00="0.8660254" m01="0" m02="-0.5" m03="0"
              m10="0" m11="1" m12="0" m13="0"
              m20="0.5" m21="0" m22="0.8660254" m23="0"
              m30="0.15" m31="0" m32="0" m33="1"/>
    </transform>
    <node>
      <meshobject filename="robot.obj" type="obj" description="base"/>
    </node>
    <node>
      <joint description="baseJoint" type="uniaxial">
        <dof description="yaw">
          <position x="0" y="0" z="0"/>
          <axis x="0" y="1" z="0"/>
          <range min="-3.1416" max="3.1416"/>
        </dof>
      </joint>
      <node>
        <transform description="turret_at">
          <translation x="0" y="0.12" z="0"/>
        </transform>
        <node>
          <transform description="turret_up">
            <rotation axis="x" radians="-1.5707963"/>
          </transform>
          <node>
            <cylinder description="turret">
              <radius value="0.1"/>
              <height value="0.26"/>
              <material r="150" g="155" b="165"/>
            </cylinder>
          </node>
        </node>
      </node>
      <node>
        <joint description="shoulderJoint" type="biaxial">
          <dof description="pitch">
            <position x="0" y="0.38" z="0"/>
            <axis x="1" y="0" z="0"/>
            <range min="-1.2" max="1.2"/>
          </dof>
          <dof description="roll">
            <position x="0" y="0.38" z="0"/>
            <axis x="0" y="0" z="1"/>
            <range min="-0.6" max="0.6"/>
          </dof>
        </joint>
        <node>
          <transform description="shoulder_at">
            <translation x="0" y="0.38" z="0"/>
          </transform>
          <node>
            <sphere description="shoulder">
              <radius value="0.085"/>
              <material r="60" g="62" b="68"/>
            </sphere>
          </node>
        </node>
        <node>
          <meshobject filename="robot.obj" type="obj" description="upper_arm"/>
        </node>
        <node>
          <joint description="elbowJoint" type="uniaxial">
            <dof description="bend">
              <position x="0" y="0.87" z="0"/>
              <axis x="1" y="0" z="0"/>
              <range min="-2.2" max="0.4"/>
            </dof>
          </joint>
          <node>
            <transform description="elbow_at">
              <translation x="0" y="0.87" z="0"/>
            </transform>
            <node>
              <sphere description="elbow">
                <radius value="0.065"/>
                <material r="60" g="62" b="68"/>
              </sphere>
            </node>
          </node>
          <node>
            <meshobject filename="robot.obj" type="obj" description="forearm"/>
          </node>
          <node>
            <joint description="wristJoint" type="poliaxial">
              <dof description="flex">
                <position x="0" y="1.25" z="0"/>
                <axis x="1" y="0" z="0"/>
                <range min="-1.4" max="1.4"/>
              </dof>
              <dof description="tilt">
                <position x="0" y="1.25" z="0"/>
                <axis x="0" y="0" z="1"/>
                <range min="-0.8" max="0.8"/>
              </dof>
              <dof description="spin">
                <position x="0" y="1.25" z="0"/>
                <axis x="0" y="1" z="0"/>
                <range min="-3.1416" max="3.1416"/>
              </dof>
            </joint>
            <node>
              <meshobject filename="robot.obj" type="obj" description="wrist"/>
            </node>
            <node>
              <meshobject filename="robot.obj" type="obj" description="finger_l"/>
            </node>
            <node>
              <meshobject filename="robot.obj" type="obj" description="finger_r">
                <material r="200" g="30" b="30"/>
              </meshobject>
            </node>
          </node>
        </node>
      </node>
    </node>
  </node>
</scene>
