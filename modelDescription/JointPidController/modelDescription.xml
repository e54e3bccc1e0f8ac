<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="JointPidController" guid="{6c808dbf-3e87-17f8-7d2f-ad67ad53ea4a}" description="Decentralised joint-space PID per motor with voltage output: feedback of q and qd, the reference&apos;s inverse kinematics as set point" author="afsmc project" version="0.1.0" generationTool="afsmc 0.1.0 (Rust FMI 2.0 export layer)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="JointPidController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
      <DisplayUnit name="mV" factor="1000"/>
    </Unit>
    <Unit name="V/rad">
      <BaseUnit kg="1" m="2" s="-3" A="-1" rad="-1"/>
      <DisplayUnit name="mV/rad" factor="1000"/>
    </Unit>
    <Unit name="V/(rad.s)">
      <BaseUnit kg="1" m="2" s="-4" A="-1" rad="-1"/>
      <DisplayUnit name="mV/(rad.s)" factor="1000"/>
    </Unit>
    <Unit name="V.s/rad">
      <BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/>
      <DisplayUnit name="mV.s/rad" factor="1000"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="State changes: initialization, termination, reset, FMU state restored"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard (refused values)"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal (a caught panic)"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="q[1]" valueReference="0" description="Measured joint position, joint 1" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.05"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="q[2]" valueReference="1" description="Measured joint position, joint 2" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.4270804751696978"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="q[3]" valueReference="2" description="Measured joint position, joint 3" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="-1.4607602683496184"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="qd[1]" valueReference="3" description="Measured joint velocity, joint 1" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="qd[2]" valueReference="4" description="Measured joint velocity, joint 2" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="qd[3]" valueReference="5" description="Measured joint velocity, joint 3" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="Xd_in[1]" valueReference="6" description="External reference position (reference = 3), axis 1" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0.7100313465239738"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="Xd_in[2]" valueReference="7" description="External reference position (reference = 3), axis 2" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0.03553118158024382"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="Xd_in[3]" valueReference="8" description="External reference position (reference = 3), axis 3" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0.27751383699756144"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="Xd_dot_in[1]" valueReference="9" description="External reference velocity (reference = 3), axis 1" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="Xd_dot_in[2]" valueReference="10" description="External reference velocity (reference = 3), axis 2" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="Xd_dot_in[3]" valueReference="11" description="External reference velocity (reference = 3), axis 3" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="u[1]" valueReference="12" description="Motor voltage command for [t, t + h], clamped to u_max, motor 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV" nominal="10"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="u[2]" valueReference="13" description="Motor voltage command for [t, t + h], clamped to u_max, motor 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV" nominal="10"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="u[3]" valueReference="14" description="Motor voltage command for [t, t + h], clamped to u_max, motor 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV" nominal="10"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="Xd[1]" valueReference="15" description="Reference position at t, axis 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="Xd[2]" valueReference="16" description="Reference position at t, axis 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="Xd[3]" valueReference="17" description="Reference position at t, axis 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="q_d[1]" valueReference="18" description="Desired joint position IK(Xd) at t, joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="q_d[2]" valueReference="19" description="Desired joint position IK(Xd) at t, joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="q_d[3]" valueReference="20" description="Desired joint position IK(Xd) at t, joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="e[1]" valueReference="21" description="Joint error q_d - q at t, joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="e[2]" valueReference="22" description="Joint error q_d - q at t, joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="e[3]" valueReference="23" description="Joint error q_d - q at t, joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="Kp[1]" valueReference="24" description="Proportional gain, joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/rad" displayUnit="mV/rad" min="0" start="1294.4526837468838"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="Kp[2]" valueReference="25" description="Proportional gain, joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/rad" displayUnit="mV/rad" min="0" start="1390.188688729047"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="Kp[3]" valueReference="26" description="Proportional gain, joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/rad" displayUnit="mV/rad" min="0" start="267.1480464"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="Ki[1]" valueReference="27" description="Integral gain, joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/(rad.s)" displayUnit="mV/(rad.s)" min="0" start="17259.36911662512"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="Ki[2]" valueReference="28" description="Integral gain, joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/(rad.s)" displayUnit="mV/(rad.s)" min="0" start="18535.84918305396"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="Ki[3]" valueReference="29" description="Integral gain, joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/(rad.s)" displayUnit="mV/(rad.s)" min="0" start="3561.973952"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="Kd[1]" valueReference="30" description="Derivative gain, joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" displayUnit="mV.s/rad" min="0" start="25.3613170936721"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="Kd[2]" valueReference="31" description="Derivative gain, joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" displayUnit="mV.s/rad" min="0" start="27.75471721822618"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="Kd[3]" valueReference="32" description="Derivative gain, joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" displayUnit="mV.s/rad" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="u_max" valueReference="33" description="Command limit; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" displayUnit="mV" min="0" start="40"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="d1_hat" valueReference="34" description="Nominal link 1 offset; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="a2_hat" valueReference="35" description="Nominal link 2 length; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="a3_hat" valueReference="36" description="Nominal link 3 length; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="path_centre[1]" valueReference="37" description="Centre of the closed reference path, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.5"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="path_centre[2]" valueReference="38" description="Centre of the closed reference path, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="path_centre[3]" valueReference="39" description="Centre of the closed reference path, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.3"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="path_amplitude[1]" valueReference="40" description="Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.2"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="path_amplitude[2]" valueReference="41" description="Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.2"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="path_amplitude[3]" valueReference="42" description="Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.1"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="path_period" valueReference="43" description="Period 2 pi / w of the reference path; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" min="0" start="10"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="p2p_start[1]" valueReference="44" description="Start of the quintic point-to-point move, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.7"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="p2p_start[2]" valueReference="45" description="Start of the quintic point-to-point move, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="p2p_start[3]" valueReference="46" description="Start of the quintic point-to-point move, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.3"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="p2p_end[1]" valueReference="47" description="End of the quintic point-to-point move, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.4"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="p2p_end[2]" valueReference="48" description="End of the quintic point-to-point move, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.2"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="p2p_end[3]" valueReference="49" description="End of the quintic point-to-point move, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.4"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="p2p_t0" valueReference="50" description="Start time of the quintic move" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" start="1"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="p2p_duration" valueReference="51" description="Duration of the quintic move; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" min="0" start="3"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="elbow" valueReference="0" description="Inverse-kinematics branch of q_d: 1 = elbow up, 2 = elbow down" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="anti_windup" valueReference="1" description="1 = freeze the integrators while the command saturates, 0 = never" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="1"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="reference" valueReference="2" description="Reference source: 1 = closed path (path_*), 2 = quintic point-to-point move (p2p_*), 3 = external (Xd_in inputs)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55"/>
      <Unknown index="14" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55"/>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55"/>
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
