<!-- FourRooms point mass. Cell units: cell (row, col) is centred at
     (x, y) = (col, 18 - row), so the top-down camera shows row 0 at the top.
     The wall geoms (named wall_*) are generated from suite/layout.py by
     suite/fourrooms.py with mujoco.MjSpec, as are the goal marker's position
     and the actuators for the chosen action space. -->
<mujoco model="fourrooms">
  <include file="common.xml"/>
  <compiler angle="radian"/>
  <!-- implicitfast: the servo's velocity gain is integrated implicitly -->
  <option timestep="0.01" integrator="implicitfast" gravity="0 0 0"/>

  <default>
    <geom contype="1" conaffinity="1" condim="3" friction="0 0 0" solref="0.02 1"/>
    <default class="wall">
      <geom type="box" material="wall"/>
    </default>
    <default class="slide">
      <!-- light damping: the continuous (force) variant coasts to a stop -->
      <joint type="slide" damping="1" limited="false"/>
    </default>
  </default>

  <worldbody>
    <light name="top_light" pos="9 9 40" dir="0 0 -1" directional="true" diffuse="0.2 0.2 0.2"/>
    <geom name="floor" type="plane" pos="9 9 0" size="9.5 9.5 10" material="floor" contype="0" conaffinity="0"/>
    <!-- orthographic: fovy is the extent shown, in length units -->
    <camera name="top" pos="9 9 30" xyaxes="1 0 0 0 1 0" projection="orthographic" fovy="19"/>
    <site name="goal" type="box" pos="0 0 0.01" size="0.45 0.45 0.01" material="goal"/>
    <body name="agent" pos="0 0 0.5">
      <joint name="x" class="slide" axis="1 0 0"/>
      <joint name="y" class="slide" axis="0 1 0"/>
      <geom name="agent" type="sphere" size="0.3" mass="1" material="agent"/>
    </body>
  </worldbody>
</mujoco>
