<?xml version='1.0' encoding='UTF-8'?>
<scene description="varteng built-in humanoid: skinned, 1.75 m, Y up, facing +Z">
  <node>
    <joint description="hipJoint" type="uniaxial">
      <dof description="flexion">
        <position x="0" y="0.95" z="0"/>
        <axis x="1" y="0" z="0"/>
        <range min="-0.5235987755982988" max="1.5707963267948966" rest="0.25"/>
      </dof>
    </joint>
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
        </node>
      </node>
    </node>
  </node>
  <node>
    <gltfmesh description="body" filename="humanoid_skin.glb" mesh="0" skin="0"/>
  </node>
</scene>
