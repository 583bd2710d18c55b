<mujoco model="chrono_sedan_quarter_front">
  <compiler autolimits="true" angle="radian"/>
  <option timestep="0.001" gravity="0 0 -9.80665" integrator="implicitfast">
    <flag contact="disable"/>
  </option>
  <visual>
    <global offwidth="1280" offheight="720"/>
    <quality shadowsize="4096"/>
    <headlight ambient="0.4 0.4 0.4"/>
  </visual>
  <default>
    <default class="/">
      <geom contype="0" conaffinity="0" mass="0"/>
    </default>
  </default>
  <asset>
    <texture name="grid" class="/" type="2d" builtin="checker" rgb1="0.32 0.33 0.35" rgb2="0.28 0.29 0.31" width="512" height="512"/>
    <material name="road" class="/" texture="grid" texrepeat="200 200" reflectance="0.05"/>
  </asset>
  <worldbody>
    <light name="sun" class="/" directional="true" pos="0 0 30" dir="0.2 0.3 -1"/>
    <geom name="ground" class="/" type="plane" size="1000 1000 0.1" material="road"/>
    <body name="chassis" pos="0 0 0.4018">
      <joint name="chassis_x" class="/" type="slide" axis="1 0 0"/>
      <joint name="chassis_z" class="/" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="378.75" diaginertia="1 1 1"/>
      <geom name="body" class="/" type="box" group="1" size="0.3 0.3 0.1" rgba="0.15 0.35 0.7 1"/>
      <body name="fl_upright" pos="0 0 -0.072021748973">
        <inertial pos="0 0 0" mass="2.7185" diaginertia="0.06116625 0.06116625 0.06116625"/>
        <joint name="fl_travel" class="/" type="slide" axis="0 0 1"/>
        <joint name="fl_lateral" class="/" type="slide" axis="0 1 0"/>
        <joint name="fl_toe" class="/" type="hinge" axis="0 0 -1"/>
        <joint name="fl_camber" class="/" type="hinge" axis="-1 0 0"/>
        <body name="fl_wheel" euler="0 0 0">
          <inertial pos="0 0 0" mass="25.803" diaginertia="0.8997 1.4995 0.8997"/>
          <joint name="fl_spin" class="/" type="hinge" axis="0 1 0" solreffriction="0.002 1" solimpfriction="0.9999 0.9999 0.001 0.5 2" frictionloss="0"/>
          <geom name="fl_tire" class="/" type="cylinder" group="1" size="0.344 0.1225" zaxis="0 1 0" rgba="0.12 0.12 0.12 1"/>
          <geom name="fl_rim" class="/" type="cylinder" group="1" size="0.21328 0.1265" zaxis="0 1 0" rgba="0.75 0.75 0.78 1"/>
          <geom name="fl_spoke" class="/" type="box" group="1" size="0.19952 0.1285 0.04" rgba="0.35 0.35 0.4 1"/>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint name="fl_lateral_kin" class="/" solref="0.002 1" solimp="0.99 0.999 0.001 0.5 2" joint1="fl_lateral" joint2="fl_travel" polycoef="0 0.0925967 -1.79789 0.98909 -7.63912"/>
    <joint name="fl_toe_kin" class="/" solref="0.002 1" solimp="0.99 0.999 0.001 0.5 2" joint1="fl_toe" joint2="fl_travel" polycoef="0 -0.626287 3.08042 -4.50225 31.3474"/>
    <joint name="fl_camber_kin" class="/" solref="0.002 1" solimp="0.99 0.999 0.001 0.5 2" joint1="fl_camber" joint2="fl_travel" polycoef="0 -0.33644 -1.11505 -0.0515971 -13.528"/>
  </equality>
  <actuator>
    <motor name="drive_fl" class="/" gear="1" joint="fl_spin"/>
    <motor name="susp_fl" class="/" gear="1" joint="fl_travel"/>
  </actuator>
</mujoco>
