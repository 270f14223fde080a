<!-- Arm2D: a 3-joint planar arm pushing a ball, in the DSAA paper's units
     (links of length 10, base at the origin, ball of radius 2 at (13, 13)).
     The arm moves in the horizontal x-y plane (gravity is along -z and acts on
     no degree of freedom). Joint angles are relative to the previous link,
     counter-clockwise positive (MuJoCo's convention; the authors' code turns
     clockwise for +1 degree). The task lines are drawn for the camera only. -->
<mujoco model="arm2d">
  <include file="common.xml"/>
  <compiler angle="degree"/>
  <option timestep="0.005" integrator="implicitfast"/>

  <default>
    <!-- arm geoms (contype 2) touch only the ball (conaffinity 2); the ball is frictionless (condim 1),
         so the arm pushes it along the contact normal, as in the authors' kinematic model -->
    <default class="link">
      <geom type="capsule" size="0.5" density="0.01" contype="2" conaffinity="1" condim="1" material="link"/>
    </default>
    <default class="hinge">
      <!-- joint limits [-90, 90] degrees: paper, appendix A.3 -->
      <joint type="hinge" axis="0 0 1" range="-90 90" limited="true" armature="50"/>
    </default>
    <!-- stiff, near-critically damped servos (armature = geared-motor rotor inertia): a 1 degree
         move settles to within 0.05 degree in 40 substeps (0.2 s) -->
    <default class="servo">
      <position kp="160000" kv="8000"/>
    </default>
  </default>

  <worldbody>
    <light name="top_light" pos="10 10 60" dir="0 0 -1" directional="true" diffuse="0.2 0.2 0.2"/>
    <geom name="floor" type="plane" pos="0 0 -2.5" size="31 31 10" material="floor" contype="0" conaffinity="0"/>
    <!-- orthographic: fovy is the extent shown, in length units -->
    <camera name="top" pos="0 0 80" xyaxes="1 0 0 0 1 0" projection="orthographic" fovy="62"/>
    <geom name="line_easy" type="box" pos="0 11 -2.4" size="31 0.12 0.01" material="line_easy" contype="0" conaffinity="0"/>
    <geom name="line_hard" type="box" pos="0 9 -2.4" size="31 0.12 0.01" material="line_hard" contype="0" conaffinity="0"/>
    <geom name="base" type="cylinder" size="1 0.6" material="joint" contype="0" conaffinity="0"/>

    <body name="link1">
      <joint name="joint1" class="hinge"/>
      <geom name="link1" class="link" fromto="0 0 0 10 0 0"/>
      <body name="link2" pos="10 0 0">
        <joint name="joint2" class="hinge"/>
        <geom name="link2" class="link" fromto="0 0 0 10 0 0"/>
        <body name="link3" pos="10 0 0">
          <joint name="joint3" class="hinge"/>
          <geom name="link3" class="link" fromto="0 0 0 10 0 0"/>
          <site name="fingertip" pos="10 0 0" size="0.6" material="joint"/>
        </body>
      </body>
    </body>

    <!-- The ball slides on the table: two slide joints with viscous damping and dry
         friction (frictionloss), so it moves only while pushed and stops at once. -->
    <body name="ball" pos="13 13 0">
      <joint name="ball_x" type="slide" axis="1 0 0" damping="5" frictionloss="0.5"/>
      <joint name="ball_y" type="slide" axis="0 1 0" damping="5" frictionloss="0.5"/>
      <geom name="ball" type="sphere" size="2" mass="0.2" contype="1" conaffinity="2" condim="1" material="ball"/>
    </body>
  </worldbody>

  <actuator>
    <position name="servo1" class="servo" joint="joint1"/>
    <position name="servo2" class="servo" joint="joint2"/>
    <position name="servo3" class="servo" joint="joint3"/>
  </actuator>
</mujoco>
