<robot name="hsr9">
  <link name="torso">
    <inertial>
      <origin xyz="0.01 0 0.1" rpy="0 0 0" />
      <mass value="1.8" />
      <inertia ixx="0.00675" ixy="0" ixz="0" iyy="0.00472875" iyz="0" izz="0.00472875" />
    </inertial>
    <visual>
      <origin xyz="0.01 0 0.1" />
      <geometry><box size="0.095 0.15 0.15" /></geometry>
    </visual>
    <collision name="torso_box">
      <origin xyz="0.01 0 0.1" />
      <geometry><box size="0.095 0.15 0.15" /></geometry>
    </collision>
  </link>
  <link name="head">
    <inertial>
      <origin xyz="0 0 0.045" rpy="0 0 0" />
      <mass value="0.15" />
      <inertia ixx="9.6e-05" ixy="0" ixz="0" iyy="9.6e-05" iyz="0" izz="9.6e-05" />
    </inertial>
    <visual>
      <origin xyz="0 0 0.045" />
      <geometry><sphere radius="0.04" /></geometry>
    </visual>
    <collision name="head_sphere">
      <origin xyz="0 0 0.045" />
      <geometry><sphere radius="0.04" /></geometry>
    </collision>
  </link>
  <joint name="head_fixed" type="fixed">
    <origin xyz="0.01 0 0.175" rpy="0 0 0" />
    <parent link="torso" />
    <child link="head" />
  </joint>
  <link name="l_arm">
    <inertial>
      <origin xyz="0 0 -0.09" rpy="0 0 0" />
      <mass value="0.25" />
      <inertia ixx="0.0008666667" ixy="0" ixz="0" iyy="0.0008666667" iyz="0" izz="6.666667e-05" />
    </inertial>
    <visual>
      <origin xyz="0 0 -0.09" />
      <geometry><box size="0.04 0.04 0.2" /></geometry>
    </visual>
    <collision name="l_arm_box">
      <origin xyz="0 0 -0.09" />
      <geometry><box size="0.04 0.04 0.2" /></geometry>
    </collision>
  </link>
  <joint name="l_shoulder_fixed" type="fixed">
    <origin xyz="0.01 0.1 0.15" rpy="0 0 0" />
    <parent link="torso" />
    <child link="l_arm" />
  </joint>
  <link name="r_arm">
    <inertial>
      <origin xyz="0 0 -0.09" rpy="0 0 0" />
      <mass value="0.25" />
      <inertia ixx="0.0008666667" ixy="0" ixz="0" iyy="0.0008666667" iyz="0" izz="6.666667e-05" />
    </inertial>
    <visual>
      <origin xyz="0 0 -0.09" />
      <geometry><box size="0.04 0.04 0.2" /></geometry>
    </visual>
    <collision name="r_arm_box">
      <origin xyz="0 0 -0.09" />
      <geometry><box size="0.04 0.04 0.2" /></geometry>
    </collision>
  </link>
  <joint name="r_shoulder_fixed" type="fixed">
    <origin xyz="0.01 -0.1 0.15" rpy="0 0 0" />
    <parent link="torso" />
    <child link="r_arm" />
  </joint>
  <link name="l_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 0.012" rpy="0 0 0" />
      <mass value="0.06" />
      <inertia ixx="7.38e-06" ixy="0" ixz="0" iyy="7.38e-06" iyz="0" izz="9e-06" />
    </inertial>
    <visual>
      <origin xyz="0 0 0.012" />
      <geometry><box size="0.03 0.03 0.024" /></geometry>
    </visual>
  </link>
  <link name="l_hip_roll_link">
    <inertial>
      <origin xyz="0 0 -0.005" rpy="0 0 0" />
      <mass value="0.17" />
      <inertia ixx="5.7375e-05" ixy="0" ixz="0" iyy="6.410417e-05" iyz="0" izz="6.410417e-05" />
    </inertial>
    <visual>
      <origin xyz="0 0 -0.005" />
      <geometry><box size="0.05 0.045 0.045" /></geometry>
    </visual>
  </link>
  <link name="l_thigh">
    <inertial>
      <origin xyz="0 0 -0.055" rpy="0 0 0" />
      <mass value="0.14" />
      <inertia ixx="8.079167e-05" ixy="0" ixz="0" iyy="7.583333e-05" iyz="0" izz="4.229167e-05" />
    </inertial>
    <visual>
      <origin xyz="0 0 -0.055" />
      <geometry><box size="0.04 0.045 0.07" /></geometry>
    </visual>
    <collision name="l_thigh_box">
      <origin xyz="0 0 -0.055" />
      <geometry><box size="0.04 0.045 0.07" /></geometry>
    </collision>
  </link>
  <link name="l_shank">
    <inertial>
      <origin xyz="0 0 -0.055" rpy="0 0 0" />
      <mass value="0.12" />
      <inertia ixx="6.925e-05" ixy="0" ixz="0" iyy="6.5e-05" iyz="0" izz="3.625e-05" />
    </inertial>
    <visual>
      <origin xyz="0 0 -0.055" />
      <geometry><box size="0.04 0.045 0.07" /></geometry>
    </visual>
    <collision name="l_shank_box">
      <origin xyz="0 0 -0.055" />
      <geometry><box size="0.04 0.045 0.07" /></geometry>
    </collision>
  </link>
  <link name="l_ankle_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.11" />
      <inertia ixx="2.68125e-05" ixy="0" ixz="0" iyy="2.68125e-05" iyz="0" izz="3.7125e-05" />
    </inertial>
    <visual>
      <origin xyz="0 0 0" />
      <geometry><box size="0.045 0.045 0.03" /></geometry>
    </visual>
  </link>
  <link name="l_foot">
    <inertial>
      <origin xyz="0.024 0.02 -0.0225" rpy="0 0 0" />
      <mass value="0.1" />
      <inertia ixx="5.386667e-05" ixy="0" ixz="0" iyy="0.0001349417" iyz="0" izz="0.0001877417" />
    </inertial>
    <visual>
      <origin xyz="0.024 0.02 -0.0225" />
      <geometry><box size="0.127 0.08 0.008" /></geometry>
    </visual>
    <collision name="l_foot_box">
      <origin xyz="0.024 0.02 -0.0225" />
      <geometry><box size="0.127 0.08 0.008" /></geometry>
    </collision>
    <collision name="l_fsr_fl">
      <origin xyz="0.0835 0.056 -0.0265" />
      <geometry><sphere radius="0.004" /></geometry>
    </collision>
    <collision name="l_fsr_fr">
      <origin xyz="0.0835 -0.016 -0.0265" />
      <geometry><sphere radius="0.004" /></geometry>
    </collision>
    <collision name="l_fsr_bl">
      <origin xyz="-0.0355 0.056 -0.0265" />
      <geometry><sphere radius="0.004" /></geometry>
    </collision>
    <collision name="l_fsr_br">
      <origin xyz="-0.0355 -0.016 -0.0265" />
      <geometry><sphere radius="0.004" /></geometry>
    </collision>
  </link>
  <joint name="l_hip_yaw" type="revolute">
    <origin xyz="0 0.03 0" rpy="0 0 0" />
    <parent link="torso" />
    <child link="l_hip_yaw_link" />
    <axis xyz="0 0 1" />
    <limit lower="-1.413717" upper="1.413717" effort="4.1" velocity="4.817109" />
  </joint>
  <joint name="l_hip_roll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="l_hip_yaw_link" />
    <child link="l_hip_roll_link" />
    <axis xyz="1 0 0" />
    <limit lower="-0.9424778" upper="0.9424778" effort="4.1" velocity="4.817109" />
  </joint>
  <joint name="l_hip_pitch" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="l_hip_roll_link" />
    <child link="l_thigh" />
    <axis xyz="0 1 0" />
    <limit lower="-1.256637" upper="1.256637" effort="4.1" velocity="4.817109" />
  </joint>
  <joint name="l_knee" type="revolute">
    <origin xyz="0 0 -0.11" rpy="0 0 0" />
    <parent link="l_thigh" />
    <child link="l_shank" />
    <axis xyz="0 1 0" />
    <limit lower="0" upper="2.199115" effort="4.1" velocity="4.817109" />
  </joint>
  <joint name="l_ankle_pitch" type="revolute">
    <origin xyz="0 0 -0.11" rpy="0 0 0" />
    <parent link="l_shank" />
    <child link="l_ankle_pitch_link" />
    <axis xyz="0 1 0" />
    <limit lower="-1.413717" upper="1.413717" effort="4.1" velocity="4.817109" />
  </joint>
  <joint name="l_ankle_roll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="l_ankle_pitch_link" />
    <child link="l_foot" />
    <axis xyz="1 0 0" />
    <limit lower="-1.413717" upper="1.413717" effort="4.1" velocity="4.817109" />
  </joint>
  <link name="r_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 0.012" rpy="0 0 0" />
      <mass value="0.06" />
      <inertia ixx="7.38e-06" ixy="0" ixz="0" iyy="7.38e-06" iyz="0" izz="9e-06" />
    </inertial>
    <visual>
      <origin xyz="0 0 0.012" />
      <geometry><box size="0.03 0.03 0.024" /></geometry>
    </visual>
  </link>
  <link name="r_hip_roll_link">
    <inertial>
      <origin xyz="0 0 -0.005" rpy="0 0 0" />
      <mass value="0.17" />
      <inertia ixx="5.7375e-05" ixy="0" ixz="0" iyy="6.410417e-05" iyz="0" izz="6.410417e-05" />
    </inertial>
    <visual>
      <origin xyz="0 0 -0.005" />
      <geometry><box size="0.05 0.045 0.045" /></geometry>
    </visual>
  </link>
  <link name="r_thigh">
    <inertial>
      <origin xyz="0 0 -0.055" rpy="0 0 0" />
      <mass value="0.14" />
      <inertia ixx="8.079167e-05" ixy="0" ixz="0" iyy="7.583333e-05" iyz="0" izz="4.229167e-05" />
    </inertial>
    <visual>
      <origin xyz="0 0 -0.055" />
      <geometry><box size="0.04 0.045 0.07" /></geometry>
    </visual>
    <collision name="r_thigh_box">
      <origin xyz="0 0 -0.055" />
      <geometry><box size="0.04 0.045 0.07" /></geometry>
    </collision>
  </link>
  <link name="r_shank">
    <inertial>
      <origin xyz="0 0 -0.055" rpy="0 0 0" />
      <mass value="0.12" />
      <inertia ixx="6.925e-05" ixy="0" ixz="0" iyy="6.5e-05" iyz="0" izz="3.625e-05" />
    </inertial>
    <visual>
      <origin xyz="0 0 -0.055" />
      <geometry><box size="0.04 0.045 0.07" /></geometry>
    </visual>
    <collision name="r_shank_box">
      <origin xyz="0 0 -0.055" />
      <geometry><box size="0.04 0.045 0.07" /></geometry>
    </collision>
  </link>
  <link name="r_ankle_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.11" />
      <inertia ixx="2.68125e-05" ixy="0" ixz="0" iyy="2.68125e-05" iyz="0" izz="3.7125e-05" />
    </inertial>
    <visual>
      <origin xyz="0 0 0" />
      <geometry><box size="0.045 0.045 0.03" /></geometry>
    </visual>
  </link>
  <link name="r_foot">
    <inertial>
      <origin xyz="0.024 -0.02 -0.0225" rpy="0 0 0" />
      <mass value="0.1" />
      <inertia ixx="5.386667e-05" ixy="0" ixz="0" iyy="0.0001349417" iyz="0" izz="0.0001877417" />
    </inertial>
    <visual>
      <origin xyz="0.024 -0.02 -0.0225" />
      <geometry><box size="0.127 0.08 0.008" /></geometry>
    </visual>
    <collision name="r_foot_box">
      <origin xyz="0.024 -0.02 -0.0225" />
      <geometry><box size="0.127 0.08 0.008" /></geometry>
    </collision>
    <collision name="r_fsr_fl">
      <origin xyz="0.0835 0.016 -0.0265" />
      <geometry><sphere radius="0.004" /></geometry>
    </collision>
    <collision name="r_fsr_fr">
      <origin xyz="0.0835 -0.056 -0.0265" />
      <geometry><sphere radius="0.004" /></geometry>
    </collision>
    <collision name="r_fsr_bl">
      <origin xyz="-0.0355 0.016 -0.0265" />
      <geometry><sphere radius="0.004" /></geometry>
    </collision>
    <collision name="r_fsr_br">
      <origin xyz="-0.0355 -0.056 -0.0265" />
      <geometry><sphere radius="0.004" /></geometry>
    </collision>
  </link>
  <joint name="r_hip_yaw" type="revolute">
    <origin xyz="0 -0.03 0" rpy="0 0 0" />
    <parent link="torso" />
    <child link="r_hip_yaw_link" />
    <axis xyz="0 0 1" />
    <limit lower="-1.413717" upper="1.413717" effort="4.1" velocity="4.817109" />
  </joint>
  <joint name="r_hip_roll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="r_hip_yaw_link" />
    <child link="r_hip_roll_link" />
    <axis xyz="1 0 0" />
    <limit lower="-0.9424778" upper="0.9424778" effort="4.1" velocity="4.817109" />
  </joint>
  <joint name="r_hip_pitch" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="r_hip_roll_link" />
    <child link="r_thigh" />
    <axis xyz="0 1 0" />
    <limit lower="-1.256637" upper="1.256637" effort="4.1" velocity="4.817109" />
  </joint>
  <joint name="r_knee" type="revolute">
    <origin xyz="0 0 -0.11" rpy="0 0 0" />
    <parent link="r_thigh" />
    <child link="r_shank" />
    <axis xyz="0 1 0" />
    <limit lower="0" upper="2.199115" effort="4.1" velocity="4.817109" />
  </joint>
  <joint name="r_ankle_pitch" type="revolute">
    <origin xyz="0 0 -0.11" rpy="0 0 0" />
    <parent link="r_shank" />
    <child link="r_ankle_pitch_link" />
    <axis xyz="0 1 0" />
    <limit lower="-1.413717" upper="1.413717" effort="4.1" velocity="4.817109" />
  </joint>
  <joint name="r_ankle_roll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="r_ankle_pitch_link" />
    <child link="r_foot" />
    <axis xyz="1 0 0" />
    <limit lower="-1.413717" upper="1.413717" effort="4.1" velocity="4.817109" />
  </joint>
</robot>