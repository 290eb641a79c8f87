<?xml version="1.0"?>
<robot name="ui_urdf">
  <link name="base"/>
  <link name="arm">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="2"/>
      <inertia ixx="0" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="j1" type="continuous">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.3" rpy="0 pi/2 0"/><axis xyz="0 1 0"/>
  </joint>
</robot>
