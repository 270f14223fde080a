<!-- Shared materials and visual settings for every dsaa-bench model.
     Included by each model file with <include file="common.xml"/>. -->
<mujoco>
  <visual>
    <!-- offscreen framebuffer: the largest render/pixel size the envs accept -->
    <global offwidth="640" offheight="640"/>
    <!-- coarse tessellation: capsules and spheres seen from above need few slices, and renders are 2-3x faster -->
    <quality shadowsize="0" numslices="12" numstacks="6"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.4 0.4 0.4" specular="0 0 0"/>
    <map znear="0.01"/>
  </visual>

  <asset>
    <!-- plain colours, no textures: pixel observations carry only the task's state -->
    <material name="floor" rgba="0.85 0.85 0.8 1" reflectance="0"/>
    <material name="wall" rgba="0.24 0.24 0.28 1"/>
    <material name="agent" rgba="0.85 0.2 0.15 1"/>
    <material name="goal" rgba="0.25 0.7 0.3 0.6"/>
    <material name="link" rgba="0.25 0.4 0.75 1"/>
    <material name="joint" rgba="0.15 0.2 0.35 1"/>
    <material name="ball" rgba="0.9 0.55 0.1 1"/>
    <material name="line_easy" rgba="0.2 0.75 0.25 1"/>
    <material name="line_hard" rgba="0.85 0.15 0.15 1"/>
  </asset>
</mujoco>
