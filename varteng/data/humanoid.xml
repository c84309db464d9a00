<?xml version='1.0' encoding='UTF-8'?>
<scene description="varteng built-in humanoid: 1.75 m, Y up, facing +Z">
  <node>
    <joint description="hipJoint" type="uniaxial">
      <dof description="flexion">
        <position x="0" y="0.95" z="0"/>
        <axis x="1" y="0" z="0"/>
        <range min="-0.5235987755982988" max="1.5707963267948966" rest="0.25"/>
      </dof>
    </joint>
    <node>
      <transform description="pelvis_at">
        <translation x="0" y="0.88" z="0"/>
      </transform>
      <node>
        <transform description="pelvis_dir">
          <rotation axis="x" radians="-1.5707963267948966"/>
        </transform>
        <node>
          <cylinder description="pelvis">
            <radius value="0.14"/>
            <height value="0.17000000000000004"/>
            <material r="50" g="55" b="70"/>
          </cylinder>
        </node>
      </node>
    </node>
    <node>
      <joint description="bellyJoint" type="polyaxial">
        <dof description="flexion">
          <position x="0" y="1.05" z="0"/>
          <axis x="1" y="0" z="0"/>
          <range min="-0.4363323129985824" max="0.7853981633974483" rest="0.35714285714285715"/>
        </dof>
        <dof description="adduction">
          <position x="0" y="1.05" z="0"/>
          <axis x="0" y="0" z="1"/>
          <range min="-0.5235987755982988" max="0.5235987755982988" rest="0.5"/>
        </dof>
        <dof description="twist">
          <position x="0" y="1.05" z="0"/>
          <axis x="0" y="1" z="0"/>
          <range min="-0.5235987755982988" max="0.5235987755982988" rest="0.5"/>
        </dof>
      </joint>
      <node>
        <transform description="belly_at">
          <translation x="0" y="1.05" z="0"/>
        </transform>
        <node>
          <transform description="belly_dir">
            <rotation axis="x" radians="-1.5707963267948966"/>
          </transform>
          <node>
            <cylinder description="belly">
              <radius value="0.13"/>
              <height value="0.16999999999999993"/>
              <material r="60" g="110" b="180"/>
            </cylinder>
          </node>
        </node>
      </node>
      <node>
        <joint description="chestJoint" type="polyaxial">
          <dof description="flexion">
            <position x="0" y="1.22" z="0"/>
            <axis x="1" y="0" z="0"/>
            <range min="-0.3490658503988659" max="0.6108652381980153" rest="0.36363636363636365"/>
          </dof>
          <dof description="adduction">
            <position x="0" y="1.22" z="0"/>
            <axis x="0" y="0" z="1"/>
            <range min="-0.4363323129985824" max="0.4363323129985824" rest="0.5"/>
          </dof>
          <dof description="twist">
            <position x="0" y="1.22" z="0"/>
            <axis x="0" y="1" z="0"/>
            <range min="-0.6108652381980153" max="0.6108652381980153" rest="0.5"/>
          </dof>
        </joint>
        <node>
          <transform description="chest_at">
            <translation x="0" y="1.22" z="0"/>
          </transform>
          <node>
            <transform description="chest_dir">
              <rotation axis="x" radians="-1.5707963267948966"/>
            </transform>
            <node>
              <cylinder description="chest">
                <radius value="0.15"/>
                <height value="0.25"/>
                <material r="60" g="110" b="180"/>
              </cylinder>
            </node>
          </node>
        </node>
        <node>
          <transform description="shoulders_at">
            <translation x="0" y="1.44" z="0"/>
          </transform>
          <node>
            <sphere description="shoulders">
              <radius value="0.13"/>
              <material r="60" g="110" b="180"/>
            </sphere>
          </node>
        </node>
        <node>
          <joint description="headJoint" type="polyaxial">
            <dof description="flexion">
              <position x="0" y="1.5" z="0"/>
              <axis x="1" y="0" z="0"/>
              <range min="-0.8726646259971648" max="1.0471975511965976" rest="0.45454545454545453"/>
            </dof>
            <dof description="adduction">
              <position x="0" y="1.5" z="0"/>
              <axis x="0" y="0" z="1"/>
              <range min="-0.6981317007977318" max="0.6981317007977318" rest="0.5"/>
            </dof>
            <dof description="twist">
              <position x="0" y="1.5" z="0"/>
              <axis x="0" y="1" z="0"/>
              <range min="-1.2217304763960306" max="1.2217304763960306" rest="0.5"/>
            </dof>
          </joint>
          <node>
            <transform description="neck_at">
              <translation x="0" y="1.5" z="0"/>
            </transform>
            <node>
              <transform description="neck_dir">
                <rotation axis="x" radians="-1.5707963267948966"/>
              </transform>
              <node>
                <cylinder description="neck">
                  <radius value="0.045"/>
                  <height value="0.06000000000000005"/>
                  <material r="224" g="182" b="150"/>
                </cylinder>
              </node>
            </node>
          </node>
          <node>
            <transform description="head_at">
              <translation x="0" y="1.645" z="0.01"/>
            </transform>
            <node>
              <sphere description="head">
                <radius value="0.105"/>
                <material r="224" g="182" b="150"/>
              </sphere>
            </node>
          </node>
          <node>
            <transform description="hair_at">
              <translation x="0" y="1.675" z="-0.015"/>
            </transform>
            <node>
              <sphere description="hair">
                <radius value="0.1"/>
                <material r="70" g="45" b="30"/>
              </sphere>
            </node>
          </node>
        </node>
        <node>
          <joint description="L_armJoint" type="polyaxial">
            <dof description="flexion">
              <position x="0.2" y="1.43" z="0"/>
              <axis x="-1" y="0" z="0"/>
              <range min="-0.8726646259971648" max="2.9670597283903604" rest="0.22727272727272727"/>
              <comfort_range min="-0.5235987755982988" max="1.5707963267948966"/>
            </dof>
            <dof description="adduction">
              <position x="0.2" y="1.43" z="0"/>
              <axis x="0" y="0" z="-1"/>
              <range min="-2.9670597283903604" max="0.5235987755982988" rest="0.8500000000000001"/>
            </dof>
            <dof description="twist">
              <position x="0.2" y="1.43" z="0"/>
              <axis x="0" y="1" z="0"/>
              <range min="-1.3962634015954636" max="1.3962634015954636" rest="0.5"/>
            </dof>
          </joint>
          <node>
            <transform description="L_shoulder_at">
              <translation x="0.2" y="1.43" z="0"/>
            </transform>
            <node>
              <sphere description="L_shoulder">
                <radius value="0.055"/>
                <material r="60" g="110" b="180"/>
              </sphere>
            </node>
          </node>
          <node>
            <transform description="L_upperarm_at">
              <translation x="0.2" y="1.43" z="0"/>
            </transform>
            <node>
              <transform description="L_upperarm_dir">
                <rotation axis="x" radians="1.5707963267948966"/>
              </transform>
              <node>
                <cylinder description="L_upperarm">
                  <radius value="0.05"/>
                  <height value="0.30000000000000004"/>
                  <material r="60" g="110" b="180"/>
                </cylinder>
              </node>
            </node>
          </node>
          <node>
            <joint description="L_forearmJoint" type="biaxial">
              <dof description="flexion">
                <position x="0.2" y="1.13" z="0"/>
                <axis x="-1" y="0" z="0"/>
                <range min="0" max="2.530727415391778" rest="0"/>
              </dof>
              <dof description="adduction">
                <position x="0.2" y="1.13" z="0"/>
                <axis x="0" y="1" z="0"/>
                <range min="-1.3962634015954636" max="1.3962634015954636" rest="0.5"/>
              </dof>
            </joint>
            <node>
              <transform description="L_elbow_at">
                <translation x="0.2" y="1.13" z="0"/>
              </transform>
              <node>
                <sphere description="L_elbow">
                  <radius value="0.045"/>
                  <material r="60" g="110" b="180"/>
                </sphere>
              </node>
            </node>
            <node>
              <transform description="L_forearm_at">
                <translation x="0.2" y="1.13" z="0"/>
              </transform>
              <node>
                <transform description="L_forearm_dir">
                  <rotation axis="x" radians="1.5707963267948966"/>
                </transform>
                <node>
                  <cylinder description="L_forearm">
                    <radius value="0.04"/>
                    <height value="0.2599999999999999"/>
                    <material r="224" g="182" b="150"/>
                  </cylinder>
                </node>
              </node>
            </node>
            <node>
              <joint description="L_handJoint" type="biaxial">
                <dof description="flexion">
                  <position x="0.2" y="0.87" z="0"/>
                  <axis x="0" y="0" z="-1"/>
                  <range min="-1.2217304763960306" max="1.3962634015954636" rest="0.4666666666666667"/>
                </dof>
                <dof description="adduction">
                  <position x="0.2" y="0.87" z="0"/>
                  <axis x="1" y="0" z="0"/>
                  <range min="-0.4363323129985824" max="0.6108652381980153" rest="0.4166666666666667"/>
                  <modifier>
                    <relation dof="FLEX"/>
                    <point x="0" y="-0.17453292519943295"/>
                    <point x="0.3" y="-0.4363323129985824"/>
                    <point x="0.7" y="-0.4363323129985824"/>
                    <point x="1" y="-0.17453292519943295"/>
                    <point x="0" y="0.2617993877991494"/>
                    <point x="0.3" y="0.6108652381980153"/>
                    <point x="0.7" y="0.6108652381980153"/>
                    <point x="1" y="0.2617993877991494"/>
                  </modifier>
                </dof>
              </joint>
              <node>
                <transform description="L_wrist_at">
                  <translation x="0.2" y="0.87" z="0"/>
                </transform>
                <node>
                  <sphere description="L_wrist">
                    <radius value="0.035"/>
                    <material r="224" g="182" b="150"/>
                  </sphere>
                </node>
              </node>
              <node>
                <transform description="L_hand_at">
                  <translation x="0.2" y="0.87" z="0"/>
                </transform>
                <node>
                  <transform description="L_hand_dir">
                    <rotation axis="x" radians="1.5707963267948966"/>
                  </transform>
                  <node>
                    <cylinder description="L_hand">
                      <radius value="0.04"/>
                      <height value="0.17000000000000004"/>
                      <material r="224" g="182" b="150"/>
                    </cylinder>
                  </node>
                </node>
              </node>
            </node>
          </node>
        </node>
        <node>
          <joint description="R_armJoint" type="polyaxial">
            <dof description="flexion">
              <position x="-0.2" y="1.43" z="0"/>
              <axis x="-1" y="0" z="0"/>
              <range min="-0.8726646259971648" max="2.9670597283903604" rest="0.22727272727272727"/>
              <comfort_range min="-0.5235987755982988" max="1.5707963267948966"/>
            </dof>
            <dof description="adduction">
              <position x="-0.2" y="1.43" z="0"/>
              <axis x="0" y="0" z="1"/>
              <range min="-2.9670597283903604" max="0.5235987755982988" rest="0.8500000000000001"/>
            </dof>
            <dof description="twist">
              <position x="-0.2" y="1.43" z="0"/>
              <axis x="0" y="-1" z="0"/>
              <range min="-1.3962634015954636" max="1.3962634015954636" rest="0.5"/>
            </dof>
          </joint>
          <node>
            <transform description="R_shoulder_at">
              <translation x="-0.2" y="1.43" z="0"/>
            </transform>
            <node>
              <sphere description="R_shoulder">
                <radius value="0.055"/>
                <material r="60" g="110" b="180"/>
              </sphere>
            </node>
          </node>
          <node>
            <transform description="R_upperarm_at">
              <translation x="-0.2" y="1.43" z="0"/>
            </transform>
            <node>
              <transform description="R_upperarm_dir">
                <rotation axis="x" radians="1.5707963267948966"/>
              </transform>
              <node>
                <cylinder description="R_upperarm">
                  <radius value="0.05"/>
                  <height value="0.30000000000000004"/>
                  <material r="60" g="110" b="180"/>
                </cylinder>
              </node>
            </node>
          </node>
          <node>
            <joint description="R_forearmJoint" type="biaxial">
              <dof description="flexion">
                <position x="-0.2" y="1.13" z="0"/>
                <axis x="-1" y="0" z="0"/>
                <range min="0" max="2.530727415391778" rest="0"/>
              </dof>
              <dof description="adduction">
                <position x="-0.2" y="1.13" z="0"/>
                <axis x="0" y="-1" z="0"/>
                <range min="-1.3962634015954636" max="1.3962634015954636" rest="0.5"/>
              </dof>
            </joint>
            <node>
              <transform description="R_elbow_at">
                <translation x="-0.2" y="1.13" z="0"/>
              </transform>
              <node>
                <sphere description="R_elbow">
                  <radius value="0.045"/>
                  <material r="60" g="110" b="180"/>
                </sphere>
              </node>
            </node>
            <node>
              <transform description="R_forearm_at">
                <translation x="-0.2" y="1.13" z="0"/>
              </transform>
              <node>
                <transform description="R_forearm_dir">
                  <rotation axis="x" radians="1.5707963267948966"/>
                </transform>
                <node>
                  <cylinder description="R_forearm">
                    <radius value="0.04"/>
                    <height value="0.2599999999999999"/>
                    <material r="224" g="182" b="150"/>
                  </cylinder>
                </node>
              </node>
            </node>
            <node>
              <joint description="R_handJoint" type="biaxial">
                <dof description="flexion">
                  <position x="-0.2" y="0.87" z="0"/>
                  <axis x="0" y="0" z="1"/>
                  <range min="-1.2217304763960306" max="1.3962634015954636" rest="0.4666666666666667"/>
                </dof>
                <dof description="adduction">
                  <position x="-0.2" y="0.87" z="0"/>
                  <axis x="1" y="0" z="0"/>
                  <range min="-0.4363323129985824" max="0.6108652381980153" rest="0.4166666666666667"/>
                  <modifier>
                    <relation dof="FLEX"/>
                    <point x="0" y="-0.17453292519943295"/>
                    <point x="0.3" y="-0.4363323129985824"/>
                    <point x="0.7" y="-0.4363323129985824"/>
                    <point x="1" y="-0.17453292519943295"/>
                    <point x="0" y="0.2617993877991494"/>
                    <point x="0.3" y="0.6108652381980153"/>
                    <point x="0.7" y="0.6108652381980153"/>
                    <point x="1" y="0.2617993877991494"/>
                  </modifier>
                </dof>
              </joint>
              <node>
                <transform description="R_wrist_at">
                  <translation x="-0.2" y="0.87" z="0"/>
                </transform>
                <node>
                  <sphere description="R_wrist">
                    <radius value="0.035"/>
                    <material r="224" g="182" b="150"/>
                  </sphere>
                </node>
              </node>
              <node>
                <transform description="R_hand_at">
                  <translation x="-0.2" y="0.87" z="0"/>
                </transform>
                <node>
                  <transform description="R_hand_dir">
                    <rotation axis="x" radians="1.5707963267948966"/>
                  </transform>
                  <node>
                    <cylinder description="R_hand">
                      <radius value="0.04"/>
                      <height value="0.17000000000000004"/>
                      <material r="224" g="182" b="150"/>
                    </cylinder>
                  </node>
                </node>
              </node>
            </node>
          </node>
        </node>
      </node>
    </node>
    <node>
      <joint description="L_thighJoint" type="polyaxial">
        <dof description="flexion">
          <position x="0.09" y="0.92" z="0"/>
          <axis x="-1" y="0" z="0"/>
          <range min="-0.5235987755982988" max="2.0943951023931953" rest="0.2"/>
          <comfort_range min="-0.17453292519943295" max="1.2217304763960306"/>
        </dof>
        <dof description="adduction">
          <position x="0.09" y="0.92" z="0"/>
          <axis x="0" y="0" z="-1"/>
          <range min="-0.7853981633974483" max="0.5235987755982988" rest="0.6000000000000001"/>
        </dof>
        <dof description="twist">
          <position x="0.09" y="0.92" z="0"/>
          <axis x="0" y="1" z="0"/>
          <range min="-0.6981317007977318" max="0.7853981633974483" rest="0.4705882352941176"/>
        </dof>
      </joint>
      <node>
        <transform description="L_hip_at">
          <translation x="0.09" y="0.92" z="0"/>
        </transform>
        <node>
          <sphere description="L_hip">
            <radius value="0.075"/>
            <material r="50" g="55" b="70"/>
          </sphere>
        </node>
      </node>
      <node>
        <transform description="L_thigh_at">
          <translation x="0.09" y="0.92" z="0"/>
        </transform>
        <node>
          <transform description="L_thigh_dir">
            <rotation axis="x" radians="1.5707963267948966"/>
          </transform>
          <node>
            <cylinder description="L_thigh">
              <radius value="0.07"/>
              <height value="0.42000000000000004"/>
              <material r="50" g="55" b="70"/>
            </cylinder>
          </node>
        </node>
      </node>
      <node>
        <joint description="L_legJoint" type="uniaxial">
          <dof description="flexion">
            <position x="0.09" y="0.5" z="0"/>
            <axis x="1" y="0" z="0"/>
            <range min="0" max="2.443460952792061" rest="0"/>
            <comfort_range min="0" max="1.5707963267948966"/>
            <evoluta>
              <ponto1 x="0" y="0" z="0"/>
              <ponto2 x="0" y="0.004" z="-0.004"/>
              <ponto3 x="0" y="0.008" z="-0.01"/>
              <ponto4 x="0" y="0.01" z="-0.016"/>
            </evoluta>
          </dof>
        </joint>
        <node>
          <transform description="L_knee_at">
            <translation x="0.09" y="0.5" z="0"/>
          </transform>
          <node>
            <sphere description="L_knee">
              <radius value="0.06"/>
              <material r="50" g="55" b="70"/>
            </sphere>
          </node>
        </node>
        <node>
          <transform description="L_shin_at">
            <translation x="0.09" y="0.5" z="0"/>
          </transform>
          <node>
            <transform description="L_shin_dir">
              <rotation axis="x" radians="1.5707963267948966"/>
            </transform>
            <node>
              <cylinder description="L_shin">
                <radius value="0.05"/>
                <height value="0.42"/>
                <material r="50" g="55" b="70"/>
              </cylinder>
            </node>
          </node>
        </node>
        <node>
          <joint description="L_footJoint" type="biaxial">
            <dof description="flexion">
              <position x="0.09" y="0.08" z="0"/>
              <axis x="-1" y="0" z="0"/>
              <range min="-0.7853981633974483" max="0.3490658503988659" rest="0.6923076923076923"/>
            </dof>
            <dof description="adduction">
              <position x="0.09" y="0.08" z="0"/>
              <axis x="0" y="0" z="1"/>
              <range min="-0.3490658503988659" max="0.5235987755982988" rest="0.4"/>
            </dof>
          </joint>
          <node>
            <transform description="L_ankle_at">
              <translation x="0.09" y="0.08" z="0"/>
            </transform>
            <node>
              <sphere description="L_ankle">
                <radius value="0.045"/>
                <material r="40" g="30" b="25"/>
              </sphere>
            </node>
          </node>
          <node>
            <transform description="L_foot_at">
              <translation x="0.09" y="0.04" z="-0.05"/>
            </transform>
            <node>
              <transform description="L_foot_dir">
                <rotation axis="x" radians="0"/>
              </transform>
              <node>
                <cylinder description="L_foot">
                  <radius value="0.045"/>
                  <height value="0.22000000000000003"/>
                  <material r="40" g="30" b="25"/>
                </cylinder>
              </node>
            </node>
          </node>
        </node>
      </node>
    </node>
    <node>
      <joint description="R_thighJoint" type="polyaxial">
        <dof description="flexion">
          <position x="-0.09" y="0.92" z="0"/>
          <axis x="-1" y="0" z="0"/>
          <range min="-0.5235987755982988" max="2.0943951023931953" rest="0.2"/>
          <comfort_range min="-0.17453292519943295" max="1.2217304763960306"/>
        </dof>
        <dof description="adduction">
          <position x="-0.09" y="0.92" z="0"/>
          <axis x="0" y="0" z="1"/>
          <range min="-0.7853981633974483" max="0.5235987755982988" rest="0.6000000000000001"/>
        </dof>
        <dof description="twist">
          <position x="-0.09" y="0.92" z="0"/>
          <axis x="0" y="-1" z="0"/>
          <range min="-0.6981317007977318" max="0.7853981633974483" rest="0.4705882352941176"/>
        </dof>
      </joint>
      <node>
        <transform description="R_hip_at">
          <translation x="-0.09" y="0.92" z="0"/>
        </transform>
        <node>
          <sphere description="R_hip">
            <radius value="0.075"/>
            <material r="50" g="55" b="70"/>
          </sphere>
        </node>
      </node>
      <node>
        <transform description="R_thigh_at">
          <translation x="-0.09" y="0.92" z="0"/>
        </transform>
        <node>
          <transform description="R_thigh_dir">
            <rotation axis="x" radians="1.5707963267948966"/>
          </transform>
          <node>
            <cylinder description="R_thigh">
              <radius value="0.07"/>
              <height value="0.42000000000000004"/>
              <material r="50" g="55" b="70"/>
            </cylinder>
          </node>
        </node>
      </node>
      <node>
        <joint description="R_legJoint" type="uniaxial">
          <dof description="flexion">
            <position x="-0.09" y="0.5" z="0"/>
            <axis x="1" y="0" z="0"/>
            <range min="0" max="2.443460952792061" rest="0"/>
            <comfort_range min="0" max="1.5707963267948966"/>
            <evoluta>
              <ponto1 x="0" y="0" z="0"/>
              <ponto2 x="0" y="0.004" z="-0.004"/>
              <ponto3 x="0" y="0.008" z="-0.01"/>
              <ponto4 x="0" y="0.01" z="-0.016"/>
            </evoluta>
          </dof>
        </joint>
        <node>
          <transform description="R_knee_at">
            <translation x="-0.09" y="0.5" z="0"/>
          </transform>
          <node>
            <sphere description="R_knee">
              <radius value="0.06"/>
              <material r="50" g="55" b="70"/>
            </sphere>
          </node>
        </node>
        <node>
          <transform description="R_shin_at">
            <translation x="-0.09" y="0.5" z="0"/>
          </transform>
          <node>
            <transform description="R_shin_dir">
              <rotation axis="x" radians="1.5707963267948966"/>
            </transform>
            <node>
              <cylinder description="R_shin">
                <radius value="0.05"/>
                <height value="0.42"/>
                <material r="50" g="55" b="70"/>
              </cylinder>
            </node>
          </node>
        </node>
        <node>
          <joint description="R_footJoint" type="biaxial">
            <dof description="flexion">
              <position x="-0.09" y="0.08" z="0"/>
              <axis x="-1" y="0" z="0"/>
              <range min="-0.7853981633974483" max="0.3490658503988659" rest="0.6923076923076923"/>
            </dof>
            <dof description="adduction">
              <position x="-0.09" y="0.08" z="0"/>
              <axis x="0" y="0" z="-1"/>
              <range min="-0.3490658503988659" max="0.5235987755982988" rest="0.4"/>
            </dof>
          </joint>
          <node>
            <transform description="R_ankle_at">
              <translation x="-0.09" y="0.08" z="0"/>
            </transform>
            <node>
              <sphere description="R_ankle">
                <radius value="0.045"/>
                <material r="40" g="30" b="25"/>
              </sphere>
            </node>
          </node>
          <node>
            <transform description="R_foot_at">
              <translation x="-0.09" y="0.04" z="-0.05"/>
            </transform>
            <node>
              <transform description="R_foot_dir">
                <rotation axis="x" radians="0"/>
              </transform>
              <node>
                <cylinder description="R_foot">
                  <radius value="0.045"/>
                  <height value="0.22000000000000003"/>
                  <material r="40" g="30" b="25"/>
                </cylinder>
              </node>
            </node>
          </node>
        </node>
      </node>
    </node>
  </node>
</scene>
