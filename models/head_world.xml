<!-- anv1 head world: a NAO-like head (HeadYaw + HeadPitch) with the NAO top camera, standing in front
     of a table in a plain-walled room, and one object that the library places and styles per episode.
     Names that the library looks up: joints HeadYaw, HeadPitch; actuators HeadYaw_pos, HeadPitch_pos;
     camera CameraTop; geoms object, table_top, backdrop_*, floor; light key; materials mat_checker,
     mat_gradient, mat_noise (object patterns) and, optionally, room_<pattern> (room surface patterns
     of textured dataset scenes; room_wood, room_bricks, room_blobs, room_stripes, room_clouds and room_patches are placeholders whose pixels
     the library generates) and, optionally, photo_backdrop, photo_table, photo_floor and photo_object
     (placeholders for the real photographs of photo scenes, which the library uploads per look). Nothing
     uses the room_ or photo_ materials unless a look asks for them, so the plain room renders as
     without them. Units: metres, radians. World frame: x forward, y left, z up. -->
<mujoco model="anv1_head_world">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 -9.81"/>
  <statistic extent="2" center="0.6 0 0.5"/>
  <visual>
    <!-- offscreen size is raised by the library to the configured image size -->
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024" offsamples="0"/>
    <map znear="0.01" zfar="20"/>
    <headlight ambient="0.15 0.15 0.15" diffuse="0.25 0.25 0.25" specular="0 0 0"/>
  </visual>
  <asset>
    <texture name="tex_checker" type="cube" builtin="checker" width="64" height="64"
             rgb1="1 1 1" rgb2="0.35 0.35 0.35"/>
    <texture name="tex_gradient" type="cube" builtin="gradient" width="64" height="64"
             rgb1="1 1 1" rgb2="0.3 0.3 0.3"/>
    <texture name="tex_noise" type="cube" builtin="flat" width="64" height="64"
             rgb1="1 1 1" rgb2="1 1 1" mark="random" random="0.25" markrgb="0.3 0.3 0.3"/>
    <material name="mat_checker" texture="tex_checker" texrepeat="2 2" specular="0.1"/>
    <material name="mat_gradient" texture="tex_gradient" specular="0.1"/>
    <material name="mat_noise" texture="tex_noise" specular="0.1"/>
    <!-- room surface patterns: grey, tinted by the surface colour; texrepeat is per metre -->
    <texture name="room_checker" type="2d" builtin="checker" width="64" height="64" rgb1="1 1 1"
             rgb2="0.55 0.55 0.55"/>
    <texture name="room_gradient" type="2d" builtin="gradient" width="64" height="64" rgb1="1 1 1"
             rgb2="0.4 0.4 0.4"/>
    <texture name="room_noise" type="2d" builtin="flat" width="64" height="64" rgb1="1 1 1" rgb2="1 1 1"
             mark="random" random="0.3" markrgb="0.5 0.5 0.5"/>
    <texture name="room_grid" type="2d" builtin="flat" width="64" height="64" rgb1="1 1 1" rgb2="1 1 1"
             mark="edge" markrgb="0.35 0.35 0.35"/>
    <texture name="room_cross" type="2d" builtin="flat" width="64" height="64" rgb1="1 1 1" rgb2="1 1 1"
             mark="cross" markrgb="0.35 0.35 0.35"/>
    <texture name="room_wood" type="2d" builtin="flat" width="128" height="128" rgb1="1 1 1" rgb2="1 1 1"/>
    <texture name="room_bricks" type="2d" builtin="flat" width="128" height="128" rgb1="1 1 1" rgb2="1 1 1"/>
    <texture name="room_blobs" type="2d" builtin="flat" width="128" height="128" rgb1="1 1 1" rgb2="1 1 1"/>
    <texture name="room_stripes" type="2d" builtin="flat" width="128" height="128" rgb1="1 1 1" rgb2="1 1 1"/>
    <texture name="room_clouds" type="2d" builtin="flat" width="128" height="128" rgb1="1 1 1" rgb2="1 1 1"/>
    <texture name="room_patches" type="2d" builtin="flat" width="128" height="128" rgb1="1 1 1" rgb2="1 1 1"/>
    <material name="room_checker" texture="room_checker" texrepeat="2 2" texuniform="true"/>
    <material name="room_gradient" texture="room_gradient" texrepeat="0.6 0.6" texuniform="true"/>
    <material name="room_noise" texture="room_noise" texrepeat="1.5 1.5" texuniform="true"/>
    <material name="room_grid" texture="room_grid" texrepeat="3 3" texuniform="true"/>
    <material name="room_cross" texture="room_cross" texrepeat="3 3" texuniform="true"/>
    <material name="room_wood" texture="room_wood" texrepeat="1 1" texuniform="true"/>
    <material name="room_bricks" texture="room_bricks" texrepeat="1.5 1.5" texuniform="true"/>
    <material name="room_blobs" texture="room_blobs" texrepeat="0.7 0.7" texuniform="true"/>
    <material name="room_stripes" texture="room_stripes" texrepeat="0.8 0.8" texuniform="true"/>
    <material name="room_clouds" texture="room_clouds" texrepeat="0.6 0.6" texuniform="true"/>
    <material name="room_patches" texture="room_patches" texrepeat="0.6 0.6" texuniform="true"/>
    <!-- photo scenes: 256 x 256 placeholders, filled per look with a crop of a real photograph; texrepeat
         is per metre, the object's per its largest side -->
    <texture name="photo_backdrop" type="2d" builtin="flat" width="256" height="256" rgb1="1 1 1" rgb2="1 1 1"/>
    <texture name="photo_table" type="2d" builtin="flat" width="256" height="256" rgb1="1 1 1" rgb2="1 1 1"/>
    <texture name="photo_floor" type="2d" builtin="flat" width="256" height="256" rgb1="1 1 1" rgb2="1 1 1"/>
    <texture name="photo_object" type="2d" builtin="flat" width="256" height="256" rgb1="1 1 1" rgb2="1 1 1"/>
    <material name="photo_backdrop" texture="photo_backdrop" texrepeat="0.8 0.8" texuniform="true"/>
    <material name="photo_table" texture="photo_table" texrepeat="1.2 1.2" texuniform="true"/>
    <material name="photo_floor" texture="photo_floor" texrepeat="0.8 0.8" texuniform="true"/>
    <material name="photo_object" texture="photo_object" texrepeat="1 1" texuniform="true"/>
  </asset>
  <default>
    <geom contype="0" conaffinity="0"/>
    <joint damping="0.45" armature="0.003"/>
  </default>
  <worldbody>
    <light name="key" directional="true" pos="0 0 3" dir="0.5 0.15 -0.84" diffuse="0.7 0.7 0.7"
           ambient="0.25 0.25 0.25" specular="0.1 0.1 0.1" castshadow="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" rgba="0.45 0.45 0.47 1"/>
    <!-- the plain backdrop: four walls 1.6 m from the robot, one colour -->
    <geom name="backdrop_front" type="box" pos="1.6 0 2" size="0.02 1.62 2" rgba="0.78 0.8 0.82 1"/>
    <geom name="backdrop_back" type="box" pos="-1.6 0 2" size="0.02 1.62 2" rgba="0.78 0.8 0.82 1"/>
    <geom name="backdrop_left" type="box" pos="0 1.6 2" size="1.62 0.02 2" rgba="0.78 0.8 0.82 1"/>
    <geom name="backdrop_right" type="box" pos="0 -1.6 2" size="1.62 0.02 2" rgba="0.78 0.8 0.82 1"/>
    <!-- a low table in front of the robot: its top shows in the bottom row at zero pitch -->
    <body name="table" pos="0.75 0 0">
      <geom name="table_top" type="box" pos="0 0 0.24" size="0.4 0.7 0.01" rgba="0.55 0.42 0.3 1"/>
      <geom type="box" pos="0.36 0.66 0.115" size="0.02 0.02 0.115" rgba="0.3 0.25 0.2 1"/>
      <geom type="box" pos="0.36 -0.66 0.115" size="0.02 0.02 0.115" rgba="0.3 0.25 0.2 1"/>
      <geom type="box" pos="-0.36 0.66 0.115" size="0.02 0.02 0.115" rgba="0.3 0.25 0.2 1"/>
      <geom type="box" pos="-0.36 -0.66 0.115" size="0.02 0.02 0.115" rgba="0.3 0.25 0.2 1"/>
    </body>
    <!-- NAO V5 standing: neck (HeadYaw/HeadPitch axes) 0.433 m above the floor, CameraTop 0.0539 m
         forward and 0.0679 m up from the neck, so the camera is about 0.50 m high. The robot's own
         geoms are in group 3, which the library does not draw (the camera sits inside the head). -->
    <body name="torso" pos="0 0 0.3065">
      <geom type="box" size="0.05 0.07 0.1" group="3" rgba="0.9 0.9 0.9 1"/>
      <body name="neck" pos="0 0 0.1265">
        <joint name="HeadYaw" type="hinge" axis="0 0 1" range="-2.0857 2.0857"/>
        <inertial pos="0 0 0" mass="0.08" diaginertia="0.0001 0.0001 0.0001"/>
        <body name="head" pos="0 0 0">
          <joint name="HeadPitch" type="hinge" axis="0 1 0" range="-0.671952 0.514872"/>
          <!-- head mass ~0.6 kg, centre of mass on the axes so that gravity needs no holding torque -->
          <inertial pos="0 0 0" mass="0.6" diaginertia="0.0026 0.0025 0.0016"/>
          <geom type="sphere" pos="0 0 0.05" size="0.065" group="3" rgba="0.9 0.9 0.9 1"/>
          <camera name="CameraTop" pos="0.0539 0 0.0679" xyaxes="0 -1 0 0 0 1" fovy="47.64"/>
        </body>
      </body>
    </body>
    <!-- the object: a mocap body (posed by the library); its shape, size, colour and texture are
         set per episode when the scene is drawn -->
    <body name="object_body" mocap="true" pos="0.7 0 0.5">
      <geom name="object" type="box" size="0.04 0.04 0.04" rgba="0.85 0.12 0.1 1"/>
    </body>
  </worldbody>
  <actuator>
    <!-- stiff position servos; the library moves their set points at a bounded speed -->
    <position name="HeadYaw_pos" joint="HeadYaw" kp="12" ctrlrange="-2.0857 2.0857"/>
    <position name="HeadPitch_pos" joint="HeadPitch" kp="12" ctrlrange="-0.671952 0.514872"/>
  </actuator>
</mujoco>
