<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE bodies_system SYSTEM "../../../templates/bodies.dtd">
<bodies_system>
    <links display_range="-1 3 -1 3 -1 3" view_angle="0 0">
      <link_rigid num="1" name="Link 1">
        <joint type="P_XZ" q_initial="1.0 1.0" q_min="0.0 -2.0" q_max="2.0 2.0"/>
        <physical>
          <mass>5</mass>
          <com_location>0.0 0.0 0.0</com_location>
          <end_location>0.0 0.0 0.0</end_location>
          <inertia ref="com">
            <Ixx>0.0</Ixx>
            <Iyy>0.0</Iyy>
            <Izz>0.0</Izz>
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
    </links>
</bodies_system>
