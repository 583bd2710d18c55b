<mujoco model="chrono_sedan_half">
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
      <joint name="chassis_pitch" class="/" type="hinge" axis="0 1 0"/>
      <inertial pos="0 0 0" mass="757.5" diaginertia="472.05 472.05 472.05"/>
      <geom name="body" class="/" type="box" group="1" size="2.445 0.888 0.375" pos="0 0 0.1232" rgba="0.15 0.35 0.7 1"/>
      <geom name="cabin" class="/" type="box" group="1" size="1.2225 0.7955 0.375" pos="-0.2445 0 0.8732" rgba="0.6 0.75 0.9 0.6"/>
      <site name="cg" class="/" pos="0 0 0" size="0.03"/>
      <body name="fl_upright" pos="1.388 0 -0.072021748973">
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
      <body name="rl_upright" pos="-1.388 0 -0.072386885542">
        <inertial pos="0 0 0" mass="13.175" diaginertia="0.2964375 0.2964375 0.2964375"/>
        <joint name="rl_travel" class="/" type="slide" axis="0 0 1"/>
        <joint name="rl_lateral" class="/" type="slide" axis="0 1 0"/>
        <joint name="rl_toe" class="/" type="hinge" axis="0 0 -1"/>
        <joint name="rl_camber" class="/" type="hinge" axis="-1 0 0"/>
        <body name="rl_wheel" euler="0 0 0">
          <inertial pos="0 0 0" mass="25.803" diaginertia="0.7593 1.2655 0.7593"/>
          <joint name="rl_spin" class="/" type="hinge" axis="0 1 0" solreffriction="0.002 1" solimpfriction="0.9999 0.9999 0.001 0.5 2" frictionloss="0"/>
          <geom name="rl_tire" class="/" type="cylinder" group="1" size="0.344 0.1225" zaxis="0 1 0" rgba="0.12 0.12 0.12 1"/>
          <geom name="rl_rim" class="/" type="cylinder" group="1" size="0.21328 0.1265" zaxis="0 1 0" rgba="0.75 0.75 0.78 1"/>
          <geom name="rl_spoke" class="/" type="box" group="1" size="0.19952 0.1285 0.04" rgba="0.35 0.35 0.4 1"/>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint name="fl_lateral_kin" class="/" solref="0.002 1" solimp="0.99 0.999 0.001 0.5 2" joint1="fl_lateral" joint2="fl_travel" polycoef="0 0.0925967 -1.79789 0.98909 -7.63912"/>
    <joint name="fl_toe_kin" class="/" solref="0.002 1" solimp="0.99 0.999 0.001 0.5 2" joint1="fl_toe" joint2="fl_travel" polycoef="0 -0.626287 3.08042 -4.50225 31.3474"/>
    <joint name="fl_camber_kin" class="/" solref="0.002 1" solimp="0.99 0.999 0.001 0.5 2" joint1="fl_camber" joint2="fl_travel" polycoef="0 -0.33644 -1.11505 -0.0515971 -13.528"/>
    <joint name="rl_lateral_kin" class="/" solref="0.002 1" solimp="0.99 0.999 0.001 0.5 2" joint1="rl_lateral" joint2="rl_travel" polycoef="0 -0.123649 -1.09371 0.0573491 -1.59889"/>
    <joint name="rl_toe_kin" class="/" solref="0.002 1" solimp="0.99 0.999 0.001 0.5 2" joint1="rl_toe" joint2="rl_travel" polycoef="0 0.0398947 0.0341994 0.984561 -0.464306"/>
    <joint name="rl_camber_kin" class="/" solref="0.002 1" solimp="0.99 0.999 0.001 0.5 2" joint1="rl_camber" joint2="rl_travel" polycoef="0 -0.526638 -2.26274 -2.20709 -6.12447"/>
  </equality>
  <actuator>
    <motor name="drive_fl" class="/" gear="1" joint="fl_spin"/>
    <motor name="susp_fl" class="/" gear="1" joint="fl_travel"/>
    <motor name="drive_rl" class="/" gear="1" joint="rl_spin"/>
    <motor name="susp_rl" class="/" gear="1" joint="rl_travel"/>
  </actuator>
</mujoco>
