<?xml version="1.0"?>
<!-- written by humdyn from the model "osim_legs" -->
<robot name="osim_legs">
  <link name="world"/>
  <link name="pelvis">
    <inertial>
      <origin xyz="0.019999999999999997 0.08800000000000001 0" rpy="0 0 0"/>
      <mass value="11.8"/>
      <inertia ixx="0.086" ixy="-0.002999999999999999" ixz="0.002" iyy="0.102" iyz="0.0010000000000000002" izz="0.057999999999999996"/>
    </inertial>
  </link>
  <link name="femur_r">
    <inertial>
      <origin xyz="0 -0.17500000000000002 0" rpy="0 0 0"/>
      <mass value="9.3"/>
      <inertia ixx="0.13396281029249996" ixy="0.0020595960134131546" ixz="0.0008592374370077589" iyy="0.035" iyz="-0.002959402686613067" izz="0.14103718970750007"/>
    </inertial>
  </link>
  <link name="tibia_r">
    <inertial>
      <origin xyz="0 -0.187 0" rpy="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.05000000000000002" ixy="0" ixz="0.0005" iyy="0.005" iyz="0" izz="0.05099999999999999"/>
    </inertial>
  </link>
  <link name="talus_r">
    <inertial>
      <origin xyz="0.021697409017700585 -0.02985983571899674 0.06489175117167845" rpy="0 0 0"/>
      <mass value="1.35"/>
      <inertia ixx="0.004052558662833731" ixy="0.0005799981033117795" ixz="-0.0013866184774759477" iyy="0.005302171398291151" iyz="0.0005239763678017784" izz="0.004249108509827881"/>
    </inertial>
  </link>
  <link name="toes_r">
    <inertial>
      <origin xyz="0.03280913771189188 0.0036302588022162486 0.013091283498230638" rpy="0 0 0"/>
      <mass value="0.22"/>
      <inertia ixx="0.00010095339648141533" ixy="-8.627325615165606e-6" ixz="-4.472128801886739e-6" iyy="0.00017806903918881625" iyz="4.046848516743135e-5" izz="0.00012097756432976852"/>
    </inertial>
  </link>
  <link name="femur_l">
    <inertial>
      <origin xyz="0 -0.17500000000000002 0" rpy="0 0 0"/>
      <mass value="9.3"/>
      <inertia ixx="0.13396281029249996" ixy="0.0020595960134131546" ixz="0.0008592374370077589" iyy="0.035" iyz="-0.002959402686613067" izz="0.14103718970750007"/>
    </inertial>
  </link>
  <link name="tibia_l">
    <inertial>
      <origin xyz="0 -0.187 0" rpy="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.05000000000000002" ixy="0" ixz="0.0005" iyy="0.005" iyz="0" izz="0.05099999999999999"/>
    </inertial>
  </link>
  <link name="talus_l">
    <inertial>
      <origin xyz="0.035425559020025345 -0.006700587694582195 0.06537169578678385" rpy="0 0 0"/>
      <mass value="1.35"/>
      <inertia ixx="0.003465148926167936" ixy="0.00014570986892386173" ixz="-0.0013802092955906048" iyy="0.0055086213589765455" iyz="9.049650080673725e-5" izz="0.004630068285808274"/>
    </inertial>
  </link>
  <link name="toes_l">
    <inertial>
      <origin xyz="0.03450717216655553 0.0035452862572243533 -0.007595130968063133" rpy="0 0 0"/>
      <mass value="0.22"/>
      <inertia ixx="0.00010343597081849667" ixy="1.611561005683263e-5" ixz="8.489893926323297e-6" iyy="0.00017558646485173483" iyz="3.9819843406109146e-5" izz="0.0001209775643297685"/>
    </inertial>
  </link>
  <link name="torso">
    <inertial>
      <origin xyz="-0.03 0.32000000000000006 0" rpy="0 0 0"/>
      <mass value="26.9"/>
      <inertia ixx="1.4699999999999993" ixy="0.009999999999999953" ixz="0.02" iyy="0.755" iyz="-0.03" izz="1.4299999999999984"/>
    </inertial>
  </link>
  <joint name="pelvis_ty" type="prismatic">
    <origin xyz="0.1 0 0.05" rpy="0 0 1.5707963267948966"/>
    <parent link="world"/>
    <child link="pelvis"/>
    <axis xyz="1.0 0 0"/>
    <limit lower="-0.5" upper="2.0" effort="1000000.0" velocity="1000000.0"/>
  </joint>
  <joint name="hip_flexion_r" type="revolute">
    <origin xyz="-0.05610000000000001 0.0907 0.0835" rpy="0.1001242962546044 -0.049750001456931606 -1.5757921199548717"/>
    <parent link="pelvis"/>
    <child link="femur_r"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.2" upper="2.0" effort="1000000.0" velocity="1000000.0"/>
  </joint>
  <joint name="knee_angle_r" type="revolute">
    <origin xyz="-0.0044991000299996 -0.405 -8.999400011999885e-5" rpy="0 -0.02 0"/>
    <parent link="femur_r"/>
    <child link="tibia_r"/>
    <axis xyz="0.05002742254339058 -0.02001096901735623 0.9985473539660759"/>
    <limit lower="-2.0" upper="0.2" effort="1000000.0" velocity="1000000.0"/>
  </joint>
  <joint name="ankle_angle_r" type="revolute">
    <origin xyz="0 -0.43 0" rpy="-0.17594931359214105 0.1033905026381127 -0.018346777222848637"/>
    <parent link="tibia_r"/>
    <child link="talus_r"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.0" upper="1.0" effort="1000000.0" velocity="1000000.0"/>
  </joint>
  <joint name="mtp_angle_r" type="revolute">
    <origin xyz="0.08677861814974105 -0.07505100516651184 0.10778341307284901" rpy="0.006137917733346521 -0.3803535590127239 -0.15413406821217232"/>
    <parent link="talus_r"/>
    <child link="toes_r"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.5" upper="1.0" effort="1000000.0" velocity="1000000.0"/>
  </joint>
  <joint name="hip_flexion_l" type="revolute">
    <origin xyz="-0.05610000000000001 0.0907 -0.0835" rpy="-0.1001242962546044 -0.049750001456931606 -1.5658005336349214"/>
    <parent link="pelvis"/>
    <child link="femur_l"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.2" upper="2.0" effort="1000000.0" velocity="1000000.0"/>
  </joint>
  <joint name="knee_angle_l" type="revolute">
    <origin xyz="-0.0044991000299996 -0.405 -8.999400011999885e-5" rpy="0 -0.02 0"/>
    <parent link="femur_l"/>
    <child link="tibia_l"/>
    <axis xyz="0.05002742254339058 -0.02001096901735623 0.9985473539660759"/>
    <limit lower="-2.0" upper="0.2" effort="1000000.0" velocity="1000000.0"/>
  </joint>
  <joint name="ankle_angle_l" type="revolute">
    <origin xyz="0 -0.43 0" rpy="0.17594931359214105 -0.1033905026381127 -0.018346777222848637"/>
    <parent link="tibia_l"/>
    <child link="talus_l"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.0" upper="1.0" effort="1000000.0" velocity="1000000.0"/>
  </joint>
  <joint name="mtp_angle_l" type="revolute">
    <origin xyz="0.10941457360179041 -0.036864380858441556 0.10700427367903073" rpy="-0.5532089288927522 -0.7452171506133771 0.2583875221035667"/>
    <parent link="talus_l"/>
    <child link="toes_l"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.5" upper="1.0" effort="1000000.0" velocity="1000000.0"/>
  </joint>
  <joint name="lumbar_extension" type="revolute">
    <origin xyz="0.0915 0.1207 0" rpy="0 0 -1.5207963267948965"/>
    <parent link="pelvis"/>
    <child link="torso"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.5" upper="1.0" effort="1000000.0" velocity="1000000.0"/>
  </joint>
  <link name="calcn_r"/>
  <joint name="subtalar_r" type="fixed">
    <origin xyz="-0.04878937997879002 -0.04275137973475598 -0.004573393932293616" rpy="0.531173301904339 -0.6794269993431948 -0.21788439683081498"/>
    <parent link="talus_r"/>
    <child link="calcn_r"/>
  </joint>
  <link name="calcn_l"/>
  <joint name="subtalar_l" type="fixed">
    <origin xyz="-0.04713807756897737 -0.039965649533258436 0.02024224544080602" rpy="0.08721537790430717 -0.5014268736754756 0.03308803411390972"/>
    <parent link="talus_l"/>
    <child link="calcn_l"/>
  </joint>
  <link name="R.Heel"/>
  <joint name="R.Heel_site" type="fixed">
    <origin xyz="-0.062064694034573695 -0.024744449023020962 0.0003780182968675539" rpy="0.531173301904339 -0.6794269993431948 -0.21788439683081498"/>
    <parent link="talus_r"/>
    <child link="R.Heel"/>
  </joint>
</robot>
