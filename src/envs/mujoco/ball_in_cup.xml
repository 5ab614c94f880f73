<!-- ball-in-cup: a cup moved by two actuated slides (x and z, its weight
     compensated by the task code) and a ball tied to the cup's floor by a 0.3 m
     string; everything moves in the x-z plane. The forward task swings the ball
     into the cup; the reset task lets it hang still below it again. -->
<mujoco model="ball_in_cup">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.005" gravity="0 0 -9.81"/>
  <size nconmax="50" njmax="200"/>
  <default>
    <geom contype="1" conaffinity="1" condim="3" friction="0.7 0.005 0.0001" density="1000"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="2"/>
    <default class="cup">
      <geom type="box" rgba="0.3 0.45 0.8 1"/>
    </default>
  </default>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.45 0.6 0.75" rgb2="0.05 0.05 0.1" width="256" height="256"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.3 0.32 0.35" rgb2="0.38 0.4 0.43" width="256" height="256"/>
    <material name="floor" texture="grid" texrepeat="6 6"/>
  </asset>
  <visual>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>
  <worldbody>
    <light name="lamp" pos="0 -1 2" dir="0 0.5 -1" directional="true"/>
    <camera name="front" pos="0 -1.3 -0.05" xyaxes="1 0 0 0 0 1"/>
    <geom name="floor" type="plane" pos="0 0 -0.7" size="2 2 0.1" material="floor" contype="0" conaffinity="0"/>
    <body name="cup" pos="0 0 0">
      <joint name="cup_x" type="slide" axis="1 0 0" limited="true" range="-0.4 0.4" damping="1"/>
      <joint name="cup_z" type="slide" axis="0 0 1" limited="true" range="-0.3 0.3" damping="1"/>
      <geom name="cup_floor" class="cup" pos="0 0 0" size="0.065 0.03 0.005"/>
      <geom name="cup_left" class="cup" pos="-0.06 0 0.045" size="0.005 0.03 0.04"/>
      <geom name="cup_right" class="cup" pos="0.06 0 0.045" size="0.005 0.03 0.04"/>
      <site name="anchor" pos="0 0 -0.005" size="0.005"/>
    </body>
    <!-- the ball's reference position is 5 cm above where it hangs at rest -->
    <body name="ball" pos="0 0 -0.25">
      <joint name="ball_x" type="slide" axis="1 0 0" limited="false" damping="0.002"/>
      <joint name="ball_z" type="slide" axis="0 0 1" limited="false" damping="0.002"/>
      <geom name="ball" type="sphere" size="0.025" rgba="0.9 0.3 0.2 1" density="700"/>
      <site name="ball" pos="0 0 0" size="0.005"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="string" limited="true" range="0 0.295" width="0.002" rgba="0.2 0.2 0.2 1">
      <site site="anchor"/>
      <site site="ball"/>
    </spatial>
  </tendon>
  <actuator>
    <motor name="cup_x" joint="cup_x"/>
    <motor name="cup_z" joint="cup_z"/>
  </actuator>
</mujoco>
