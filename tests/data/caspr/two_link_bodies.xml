<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE bodies_system SYSTEM "bodies.dtd">
<!-- A two-link arm (in the manner of CASPR's Example_2R_planar_XZ): refused by cablespan. -->
<bodies_system>
    <links display_range="-0.5 0.5 -0.5 0.5 -0.5 0.5" view_angle="0 0">
      <link_rigid num="1" name="Upper arm">
        <joint type="R_Y" q_initial="0.0" q_min="-1.5708" q_max="1.5708"/>
        <physical>
          <mass>1.0</mass>
          <com_location>0.1 0.0 0.0</com_location>
          <end_location>0.2 0.0 0.0</end_location>
          <inertia ref="com">
            <Ixx>0.001</Ixx>
            <Iyy>0.003</Iyy>
            <Izz>0.003</Izz>
            <Ixy>0.0</Ixy>
            <Ixz>0.0</Ixz>
            <Iyz>0.0</Iyz>
          </inertia>
        </physical>
        <parent>
          <num>0</num>
          <location>0.0 0.0 0.0</location>
        </parent>
      </link_rigid>
      <link_rigid num="2" name="Forearm">
        <joint type="R_Y" q_initial="0.0" q_min="-1.5708" q_max="1.5708"/>
        <physical>
          <mass>0.5</mass>
          <com_location>0.1 0.0 0.0</com_location>
          <end_location>0.2 0.0 0.0</end_location>
          <inertia ref="com">
            <Ixx>0.0005</Ixx>
            <Iyy>0.0015</Iyy>
            <Izz>0.0015</Izz>
            <Ixy>0.0</Ixy>
            <Ixz>0.0</Ixz>
            <Iyz>0.0</Iyz>
          </inertia>
        </physical>
        <parent>
          <num>1</num>
          <location>0.2 0.0 0.0</location>
        </parent>
      </link_rigid>
    </links>
</bodies_system>
