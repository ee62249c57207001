<!--
  metapg's cart-pole model. It reproduces the physics of dm_control's suite/cartpole.xml
  (google-deepmind/dm_control @985d094, Apache-2.0), the model RWRL's realworld cartpole
  loads: the same option, default classes, bodies, joints, geoms and actuator, with the same
  numbers. Rendering-only elements (skybox, textures, materials, lights, cameras, visual
  settings) are left out: they do not change mjModel's dynamics.

  RWRL's pole_length perturbation rewrites the pole class's geom: fromto "0 0 0 0 0 L" and
  mass L/10 (metapg/env/cartpole.cc edits this text before compiling it).
-->
<mujoco model="cart-pole">
  <option timestep="0.01" integrator="RK4">
    <flag contact="disable" energy="enable"/>
  </option>

  <default>
    <default class="pole">
      <joint type="hinge" axis="0 1 0" damping="2e-6"/>
      <geom type="capsule" fromto="0 0 0 0 0 1" size="0.045" mass="0.1"/>
    </default>
  </default>

  <worldbody>
    <geom name="floor" pos="0 0 -0.05" size="4 4 0.2" type="plane"/>
    <geom name="rail1" type="capsule" pos="0 0.07 1" zaxis="1 0 0" size="0.02 2"/>
    <geom name="rail2" type="capsule" pos="0 -0.07 1" zaxis="1 0 0" size="0.02 2"/>
    <body name="cart" pos="0 0 1">
      <joint name="slider" type="slide" limited="true" axis="1 0 0" range="-1.8 1.8"
             solreflimit="0.08 1" damping="5e-4"/>
      <geom name="cart" type="box" size="0.2 0.15 0.1" mass="1"/>
      <body name="pole_1" childclass="pole">
        <joint name="hinge_1"/>
        <geom name="pole_1"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="slide" joint="slider" gear="10" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
