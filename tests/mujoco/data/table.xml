<!-- A table that drops onto the floor on four feet with room for two contacts (MuJoCo 2.2's fixed
     nconmax): every episode ends with a full contact buffer, logged in mujoco-warnings.log. For the
     resume test of tests/mujoco/resume_check.sh (simulation_failures after a kill and a resume). -->
<mujoco>
  <size nconmax="2"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="table" pos="0 0 0.12">
      <freejoint/>
      <geom type="box" size="0.3 0.3 0.02"/>
      <geom type="sphere" pos="0.3 0.3 -0.1" size="0.03"/>
      <geom type="sphere" pos="-0.3 0.3 -0.1" size="0.03"/>
      <geom type="sphere" pos="0.3 -0.3 -0.1" size="0.03"/>
      <geom type="sphere" pos="-0.3 -0.3 -0.1" size="0.03"/>
      <body name="lid" pos="0 0 0.05">
        <joint name="lid" type="slide" axis="1 0 0" limited="true" range="-0.1 0.1"/>
        <geom type="box" size="0.05 0.05 0.01" contype="0" conaffinity="0"/>
      </body>
    </body>
  </worldbody>
  <actuator><motor joint="lid" ctrllimited="true" ctrlrange="-1 1"/></actuator>
</mujoco>
