<!-- Arm10: a 10-joint planar arm pushing a ball (the DSAA paper's Appendix A.5
     scalability arm). Ten links of length 3 (total reach 30, as Arm2D), base at
     the origin, joints in [-180, 180] degrees relative to the previous link,
     counter-clockwise positive. Ball and task lines as Arm2D: radius 2 at
     (13, 13); easy y < 11, hard y < 9. Non-adjacent links collide through the
     explicit <pair> elements below; suite/arm.py also rejects any move whose
     target pose would bring two of them into contact. -->
<mujoco model="arm10">
  <include file="common.xml"/>
  <compiler angle="degree"/>
  <option timestep="0.005" integrator="implicitfast"/>

  <default>
    <!-- as arm2d.xml: arm geoms touch only the ball, which is frictionless -->
    <default class="link">
      <geom type="capsule" size="0.25" density="0.05" contype="2" conaffinity="1" condim="1" material="link"/>
    </default>
    <default class="hinge">
      <joint type="hinge" axis="0 0 1" range="-180 180" limited="true" armature="50"/>
    </default>
    <default class="servo">
      <position kp="160000" kv="8000"/>
    </default>
  </default>

  <worldbody>
    <light name="top_light" pos="0 0 80" dir="0 0 -1" directional="true" diffuse="0.2 0.2 0.2"/>
    <geom name="floor" type="plane" pos="0 0 -2.5" size="33 33 10" material="floor" contype="0" conaffinity="0"/>
    <!-- orthographic: fovy is the extent shown, in length units -->
    <camera name="top" pos="0 0 90" xyaxes="1 0 0 0 1 0" projection="orthographic" fovy="66"/>
    <geom name="line_easy" type="box" pos="0 11 -2.4" size="33 0.12 0.01" material="line_easy" contype="0" conaffinity="0"/>
    <geom name="line_hard" type="box" pos="0 9 -2.4" size="33 0.12 0.01" material="line_hard" contype="0" conaffinity="0"/>
    <geom name="base" type="cylinder" size="0.6 0.4" material="joint" contype="0" conaffinity="0"/>

        <body name="link1" pos="0 0 0">
          <joint name="joint1" class="hinge"/>
          <geom name="link1" class="link" fromto="0 0 0 3 0 0"/>
            <body name="link2" pos="3 0 0">
              <joint name="joint2" class="hinge"/>
              <geom name="link2" class="link" fromto="0 0 0 3 0 0"/>
                <body name="link3" pos="3 0 0">
                  <joint name="joint3" class="hinge"/>
                  <geom name="link3" class="link" fromto="0 0 0 3 0 0"/>
                    <body name="link4" pos="3 0 0">
                      <joint name="joint4" class="hinge"/>
                      <geom name="link4" class="link" fromto="0 0 0 3 0 0"/>
                        <body name="link5" pos="3 0 0">
                          <joint name="joint5" class="hinge"/>
                          <geom name="link5" class="link" fromto="0 0 0 3 0 0"/>
                            <body name="link6" pos="3 0 0">
                              <joint name="joint6" class="hinge"/>
                              <geom name="link6" class="link" fromto="0 0 0 3 0 0"/>
                                <body name="link7" pos="3 0 0">
                                  <joint name="joint7" class="hinge"/>
                                  <geom name="link7" class="link" fromto="0 0 0 3 0 0"/>
                                    <body name="link8" pos="3 0 0">
                                      <joint name="joint8" class="hinge"/>
                                      <geom name="link8" class="link" fromto="0 0 0 3 0 0"/>
                                        <body name="link9" pos="3 0 0">
                                          <joint name="joint9" class="hinge"/>
                                          <geom name="link9" class="link" fromto="0 0 0 3 0 0"/>
                                            <body name="link10" pos="3 0 0">
                                              <joint name="joint10" class="hinge"/>
                                              <geom name="link10" class="link" fromto="0 0 0 3 0 0"/>
                                              <site name="fingertip" pos="3 0 0" size="0.4" material="joint"/>
                                            </body>
                                        </body>
                                    </body>
                                </body>
                            </body>
                        </body>
                    </body>
                </body>
            </body>
        </body>

    <body name="ball" pos="13 13 0">
      <joint name="ball_x" type="slide" axis="1 0 0" damping="5" frictionloss="0.5"/>
      <joint name="ball_y" type="slide" axis="0 1 0" damping="5" frictionloss="0.5"/>
      <geom name="ball" type="sphere" size="2" mass="0.2" contype="1" conaffinity="2" condim="1" material="ball"/>
    </body>
  </worldbody>

  <contact>
    <pair name="self_1_3" geom1="link1" geom2="link3"/>
    <pair name="self_1_4" geom1="link1" geom2="link4"/>
    <pair name="self_1_5" geom1="link1" geom2="link5"/>
    <pair name="self_1_6" geom1="link1" geom2="link6"/>
    <pair name="self_1_7" geom1="link1" geom2="link7"/>
    <pair name="self_1_8" geom1="link1" geom2="link8"/>
    <pair name="self_1_9" geom1="link1" geom2="link9"/>
    <pair name="self_1_10" geom1="link1" geom2="link10"/>
    <pair name="self_2_4" geom1="link2" geom2="link4"/>
    <pair name="self_2_5" geom1="link2" geom2="link5"/>
    <pair name="self_2_6" geom1="link2" geom2="link6"/>
    <pair name="self_2_7" geom1="link2" geom2="link7"/>
    <pair name="self_2_8" geom1="link2" geom2="link8"/>
    <pair name="self_2_9" geom1="link2" geom2="link9"/>
    <pair name="self_2_10" geom1="link2" geom2="link10"/>
    <pair name="self_3_5" geom1="link3" geom2="link5"/>
    <pair name="self_3_6" geom1="link3" geom2="link6"/>
    <pair name="self_3_7" geom1="link3" geom2="link7"/>
    <pair name="self_3_8" geom1="link3" geom2="link8"/>
    <pair name="self_3_9" geom1="link3" geom2="link9"/>
    <pair name="self_3_10" geom1="link3" geom2="link10"/>
    <pair name="self_4_6" geom1="link4" geom2="link6"/>
    <pair name="self_4_7" geom1="link4" geom2="link7"/>
    <pair name="self_4_8" geom1="link4" geom2="link8"/>
    <pair name="self_4_9" geom1="link4" geom2="link9"/>
    <pair name="self_4_10" geom1="link4" geom2="link10"/>
    <pair name="self_5_7" geom1="link5" geom2="link7"/>
    <pair name="self_5_8" geom1="link5" geom2="link8"/>
    <pair name="self_5_9" geom1="link5" geom2="link9"/>
    <pair name="self_5_10" geom1="link5" geom2="link10"/>
    <pair name="self_6_8" geom1="link6" geom2="link8"/>
    <pair name="self_6_9" geom1="link6" geom2="link9"/>
    <pair name="self_6_10" geom1="link6" geom2="link10"/>
    <pair name="self_7_9" geom1="link7" geom2="link9"/>
    <pair name="self_7_10" geom1="link7" geom2="link10"/>
    <pair name="self_8_10" geom1="link8" geom2="link10"/>
  </contact>

  <actuator>
    <position name="servo1" class="servo" joint="joint1"/>
    <position name="servo2" class="servo" joint="joint2"/>
    <position name="servo3" class="servo" joint="joint3"/>
    <position name="servo4" class="servo" joint="joint4"/>
    <position name="servo5" class="servo" joint="joint5"/>
    <position name="servo6" class="servo" joint="joint6"/>
    <position name="servo7" class="servo" joint="joint7"/>
    <position name="servo8" class="servo" joint="joint8"/>
    <position name="servo9" class="servo" joint="joint9"/>
    <position name="servo10" class="servo" joint="joint10"/>
  </actuator>
</mujoco>
