<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="FibrePendulum"
  guid="{f8a3c54a-88de-4b56-ae9e-8b60b30f5784}"
  description="Inverted pendulum held upright and driven by two tension-only fibres with kinematic excitation of their anchors: point-mass fibre model (n_masses per fibre), or the massless-fibre model of eqs. 1-4 (n_masses = 0)"
  author="FibrePendulum developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="FibrePendulum fmu-build"
  variableNamingConvention="structured"
  numberOfEventIndicators="22">

  <ModelExchange
    modelIdentifier="FibrePendulum"
    needsExecutionTool="false"
    completedIntegratorStepNotNeeded="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>

  <CoSimulation
    modelIdentifier="FibrePendulum"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true"
    maxOutputDerivativeOrder="1"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>

  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s2"><BaseUnit rad="1" s="-2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="Errors: misuse of the API, invalid values, failed computations"/>
    <Category name="logStatusDiscard" description="Steps the solver could not complete (fmi2Discard)"/>
    <Category name="logStatusWarning" description="Warnings: results that may not be what the master expects"/>
    <Category name="logEvents" description="Life cycle: instantiation, initialization, reset, termination, solver statistics"/>
    <Category name="logCalls" description="Every FMI function call with its arguments (verbose; enabled only through fmi2SetDebugLogging, not by loggingOn)"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="10" tolerance="1e-4" stepSize="1e-3"/>

  <ModelVariables>
    <!-- 1 --><ScalarVariable name="x" valueReference="0" causality="input" variability="continuous"
      description="Common displacement of both fibre anchors B and C along the horizontal axis, added to the harmonic excitation (driven by a controller; 0 for the paper's cases)">
      <Real unit="m" start="0"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="psi" valueReference="1" causality="input" variability="continuous"
      description="Phase shift of the harmonic excitation of anchor C against anchor B (0: the paper's symmetric excitation)">
      <Real unit="rad" displayUnit="deg" start="0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="phi" valueReference="10" causality="output" variability="continuous"
      description="Pendulum angle from the upright vertical, positive towards anchor B (continuous state)">
      <Real unit="rad" displayUnit="deg" nominal="1"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="omega" valueReference="11" causality="output" variability="continuous"
      description="Angular velocity of the pendulum, d(phi)/dt (continuous state; nominal: the order of the paper's swing, 0.35 rad at 5 Hz)">
      <Real unit="rad/s" displayUnit="deg/s" nominal="10"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="F_v1" valueReference="12" causality="output" variability="continuous"
      description="Force of fibre 1 (to anchor B) on the pendulum at D, eq. 2 (zero when slack)">
      <Real unit="N"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="F_v2" valueReference="13" causality="output" variability="continuous"
      description="Force of fibre 2 (to anchor C) on the pendulum at D, eq. 2 (zero when slack)">
      <Real unit="N"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="l_v1" valueReference="14" causality="output" variability="continuous"
      description="Length of fibre 1, distance D-B, eq. 3">
      <Real unit="m"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="l_v2" valueReference="15" causality="output" variability="continuous"
      description="Length of fibre 2, distance D-C, eq. 3">
      <Real unit="m"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="x_B" valueReference="16" causality="output" variability="continuous"
      description="Displacement of anchor B: x + x0*sin(2*pi*f*t)">
      <Real unit="m"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="x_C" valueReference="17" causality="output" variability="continuous"
      description="Displacement of anchor C: x + x0*sin(2*pi*f*t + psi)">
      <Real unit="m"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="fibre1.x[1]" valueReference="20" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 1 at the fraction 1/11 of its segments from D towards B (with n_masses = 10: point mass 1)">
      <Real unit="m"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="fibre1.x[2]" valueReference="21" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 1 at the fraction 2/11 of its segments from D towards B (with n_masses = 10: point mass 2)">
      <Real unit="m"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="fibre1.x[3]" valueReference="22" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 1 at the fraction 3/11 of its segments from D towards B (with n_masses = 10: point mass 3)">
      <Real unit="m"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="fibre1.x[4]" valueReference="23" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 1 at the fraction 4/11 of its segments from D towards B (with n_masses = 10: point mass 4)">
      <Real unit="m"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="fibre1.x[5]" valueReference="24" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 1 at the fraction 5/11 of its segments from D towards B (with n_masses = 10: point mass 5)">
      <Real unit="m"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="fibre1.x[6]" valueReference="25" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 1 at the fraction 6/11 of its segments from D towards B (with n_masses = 10: point mass 6)">
      <Real unit="m"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="fibre1.x[7]" valueReference="26" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 1 at the fraction 7/11 of its segments from D towards B (with n_masses = 10: point mass 7)">
      <Real unit="m"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="fibre1.x[8]" valueReference="27" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 1 at the fraction 8/11 of its segments from D towards B (with n_masses = 10: point mass 8)">
      <Real unit="m"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="fibre1.x[9]" valueReference="28" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 1 at the fraction 9/11 of its segments from D towards B (with n_masses = 10: point mass 9)">
      <Real unit="m"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="fibre1.x[10]" valueReference="29" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 1 at the fraction 10/11 of its segments from D towards B (with n_masses = 10: point mass 10)">
      <Real unit="m"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="fibre1.y[1]" valueReference="30" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 1 at the fraction 1/11 of its segments from D towards B (with n_masses = 10: point mass 1)">
      <Real unit="m"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="fibre1.y[2]" valueReference="31" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 1 at the fraction 2/11 of its segments from D towards B (with n_masses = 10: point mass 2)">
      <Real unit="m"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="fibre1.y[3]" valueReference="32" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 1 at the fraction 3/11 of its segments from D towards B (with n_masses = 10: point mass 3)">
      <Real unit="m"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="fibre1.y[4]" valueReference="33" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 1 at the fraction 4/11 of its segments from D towards B (with n_masses = 10: point mass 4)">
      <Real unit="m"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="fibre1.y[5]" valueReference="34" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 1 at the fraction 5/11 of its segments from D towards B (with n_masses = 10: point mass 5)">
      <Real unit="m"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="fibre1.y[6]" valueReference="35" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 1 at the fraction 6/11 of its segments from D towards B (with n_masses = 10: point mass 6)">
      <Real unit="m"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="fibre1.y[7]" valueReference="36" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 1 at the fraction 7/11 of its segments from D towards B (with n_masses = 10: point mass 7)">
      <Real unit="m"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="fibre1.y[8]" valueReference="37" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 1 at the fraction 8/11 of its segments from D towards B (with n_masses = 10: point mass 8)">
      <Real unit="m"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="fibre1.y[9]" valueReference="38" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 1 at the fraction 9/11 of its segments from D towards B (with n_masses = 10: point mass 9)">
      <Real unit="m"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="fibre1.y[10]" valueReference="39" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 1 at the fraction 10/11 of its segments from D towards B (with n_masses = 10: point mass 10)">
      <Real unit="m"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="fibre2.x[1]" valueReference="40" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 2 at the fraction 1/11 of its segments from D towards C (with n_masses = 10: point mass 1)">
      <Real unit="m"/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="fibre2.x[2]" valueReference="41" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 2 at the fraction 2/11 of its segments from D towards C (with n_masses = 10: point mass 2)">
      <Real unit="m"/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="fibre2.x[3]" valueReference="42" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 2 at the fraction 3/11 of its segments from D towards C (with n_masses = 10: point mass 3)">
      <Real unit="m"/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="fibre2.x[4]" valueReference="43" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 2 at the fraction 4/11 of its segments from D towards C (with n_masses = 10: point mass 4)">
      <Real unit="m"/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="fibre2.x[5]" valueReference="44" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 2 at the fraction 5/11 of its segments from D towards C (with n_masses = 10: point mass 5)">
      <Real unit="m"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="fibre2.x[6]" valueReference="45" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 2 at the fraction 6/11 of its segments from D towards C (with n_masses = 10: point mass 6)">
      <Real unit="m"/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="fibre2.x[7]" valueReference="46" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 2 at the fraction 7/11 of its segments from D towards C (with n_masses = 10: point mass 7)">
      <Real unit="m"/></ScalarVariable>
    <!-- 38 --><ScalarVariable name="fibre2.x[8]" valueReference="47" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 2 at the fraction 8/11 of its segments from D towards C (with n_masses = 10: point mass 8)">
      <Real unit="m"/></ScalarVariable>
    <!-- 39 --><ScalarVariable name="fibre2.x[9]" valueReference="48" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 2 at the fraction 9/11 of its segments from D towards C (with n_masses = 10: point mass 9)">
      <Real unit="m"/></ScalarVariable>
    <!-- 40 --><ScalarVariable name="fibre2.x[10]" valueReference="49" causality="output" variability="continuous"
      description="x coordinate of the point of fibre 2 at the fraction 10/11 of its segments from D towards C (with n_masses = 10: point mass 10)">
      <Real unit="m"/></ScalarVariable>
    <!-- 41 --><ScalarVariable name="fibre2.y[1]" valueReference="50" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 2 at the fraction 1/11 of its segments from D towards C (with n_masses = 10: point mass 1)">
      <Real unit="m"/></ScalarVariable>
    <!-- 42 --><ScalarVariable name="fibre2.y[2]" valueReference="51" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 2 at the fraction 2/11 of its segments from D towards C (with n_masses = 10: point mass 2)">
      <Real unit="m"/></ScalarVariable>
    <!-- 43 --><ScalarVariable name="fibre2.y[3]" valueReference="52" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 2 at the fraction 3/11 of its segments from D towards C (with n_masses = 10: point mass 3)">
      <Real unit="m"/></ScalarVariable>
    <!-- 44 --><ScalarVariable name="fibre2.y[4]" valueReference="53" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 2 at the fraction 4/11 of its segments from D towards C (with n_masses = 10: point mass 4)">
      <Real unit="m"/></ScalarVariable>
    <!-- 45 --><ScalarVariable name="fibre2.y[5]" valueReference="54" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 2 at the fraction 5/11 of its segments from D towards C (with n_masses = 10: point mass 5)">
      <Real unit="m"/></ScalarVariable>
    <!-- 46 --><ScalarVariable name="fibre2.y[6]" valueReference="55" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 2 at the fraction 6/11 of its segments from D towards C (with n_masses = 10: point mass 6)">
      <Real unit="m"/></ScalarVariable>
    <!-- 47 --><ScalarVariable name="fibre2.y[7]" valueReference="56" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 2 at the fraction 7/11 of its segments from D towards C (with n_masses = 10: point mass 7)">
      <Real unit="m"/></ScalarVariable>
    <!-- 48 --><ScalarVariable name="fibre2.y[8]" valueReference="57" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 2 at the fraction 8/11 of its segments from D towards C (with n_masses = 10: point mass 8)">
      <Real unit="m"/></ScalarVariable>
    <!-- 49 --><ScalarVariable name="fibre2.y[9]" valueReference="58" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 2 at the fraction 9/11 of its segments from D towards C (with n_masses = 10: point mass 9)">
      <Real unit="m"/></ScalarVariable>
    <!-- 50 --><ScalarVariable name="fibre2.y[10]" valueReference="59" causality="output" variability="continuous"
      description="y coordinate of the point of fibre 2 at the fraction 10/11 of its segments from D towards C (with n_masses = 10: point mass 10)">
      <Real unit="m"/></ScalarVariable>
    <!-- 51 --><ScalarVariable name="l" valueReference="100" causality="parameter" variability="fixed"
      description="Pendulum length">
      <Real unit="m" start="1" min="0"/></ScalarVariable>
    <!-- 52 --><ScalarVariable name="a" valueReference="101" causality="parameter" variability="fixed"
      description="Horizontal distance of each anchor (B, C) from the pivot A">
      <Real unit="m" start="1.2" min="0"/></ScalarVariable>
    <!-- 53 --><ScalarVariable name="d" valueReference="102" causality="parameter" variability="fixed"
      description="Distance from the pivot A to the fibre attachment D on the pendulum (d &lt;= l)">
      <Real unit="m" start="0.75" min="0"/></ScalarVariable>
    <!-- 54 --><ScalarVariable name="I_A" valueReference="103" causality="parameter" variability="fixed"
      description="Moment of inertia of the pendulum about the pivot A">
      <Real unit="kg.m2" start="3.288" min="0"/></ScalarVariable>
    <!-- 55 --><ScalarVariable name="m" valueReference="104" causality="parameter" variability="fixed"
      description="Pendulum mass (centre of mass at l/2)">
      <Real unit="kg" start="9.864" min="0"/></ScalarVariable>
    <!-- 56 --><ScalarVariable name="g" valueReference="105" causality="parameter" variability="fixed"
      description="Gravitational acceleration">
      <Real unit="m/s2" start="9.81" min="0"/></ScalarVariable>
    <!-- 57 --><ScalarVariable name="k_v" valueReference="106" causality="parameter" variability="fixed"
      description="Axial stiffness of one fibre">
      <Real unit="N/m" start="8264" min="0"/></ScalarVariable>
    <!-- 58 --><ScalarVariable name="b_v" valueReference="107" causality="parameter" variability="fixed"
      description="Axial damping coefficient of one fibre (paper: 5e-4*k_v)">
      <Real unit="N.s/m" start="4.132" min="0"/></ScalarVariable>
    <!-- 59 --><ScalarVariable name="F_pre" valueReference="108" causality="parameter" variability="fixed"
      description="Preload: static tension of each fibre at the upright equilibrium (x = 0), sets l_v0 = l_eq - F_pre/k_v">
      <Real unit="N" start="0" min="0"/></ScalarVariable>
    <!-- 60 --><ScalarVariable name="x0" valueReference="109" causality="parameter" variability="tunable"
      description="Amplitude of the harmonic excitation of the anchors, eq. 4">
      <Real unit="m" start="0.02"/></ScalarVariable>
    <!-- 61 --><ScalarVariable name="f" valueReference="110" causality="parameter" variability="tunable"
      description="Frequency of the harmonic excitation of the anchors, eq. 4">
      <Real unit="Hz" start="5" min="0"/></ScalarVariable>
    <!-- 62 --><ScalarVariable name="phi_start" valueReference="111" causality="parameter" variability="fixed"
      description="Pendulum angle at the start time">
      <Real unit="rad" displayUnit="deg" start="0"/></ScalarVariable>
    <!-- 63 --><ScalarVariable name="omega_start" valueReference="112" causality="parameter" variability="fixed"
      description="Angular velocity of the pendulum at the start time">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/></ScalarVariable>
    <!-- 64 --><ScalarVariable name="n_masses" valueReference="120" causality="parameter" variability="fixed"
      description="Point masses per fibre (0: the massless-fibre model of eqs. 1-4). Fixes the number of continuous states (8 n_masses + 2) and of event indicators (2 n_masses + 2): Model Exchange accepts only the start value this FMU was built with (fmu-build --n-masses N builds another), Co-Simulation any value in range">
      <Integer start="10" min="0" max="50"/></ScalarVariable>
    <!-- 65 --><ScalarVariable name="m_v" valueReference="113" causality="parameter" variability="fixed"
      description="Mass of one fibre, shared equally by its n_masses point masses (paper: 0.003846 carbon, 0.017783 steel wire, 0.17783, 1.269)">
      <Real unit="kg" start="0.017783" min="0"/></ScalarVariable>
    <!-- 66 --><ScalarVariable name="F_pre_paper" valueReference="114" causality="parameter" variability="fixed"
      description="Preload in the convention that reproduces the paper's preload results: each of the n_masses + 1 segment springs is shortened by F_pre_paper/k_v, a static tension of (n_masses + 1)*F_pre_paper. Adds to F_pre">
      <Real unit="N" start="0" min="0"/></ScalarVariable>
    <!-- 67 --><ScalarVariable name="clamp_force" valueReference="121" causality="parameter" variability="fixed"
      description="If true, a fibre (segment) force is clamped at zero where the damping term of eq. 2 would make it negative (push); false: eq. 2 as in the paper">
      <Boolean start="false"/></ScalarVariable>
    <!-- 68 --><ScalarVariable name="solver" valueReference="122" causality="parameter" variability="fixed"
      description="Integration method: 0 automatic (the faster for the fibres' stiffness and the tolerance), 1 Dormand-Prince 5(4) (explicit), 2 Rodas4 (stiff, banded Jacobian)">
      <Integer start="0" min="0" max="2"/></ScalarVariable>
    <!-- 69 --><ScalarVariable name="l_eq" valueReference="200" causality="calculatedParameter" variability="fixed"
      description="Fibre length at the upright equilibrium, sqrt(a^2 + d^2)">
      <Real unit="m"/></ScalarVariable>
    <!-- 70 --><ScalarVariable name="l_v0" valueReference="201" causality="calculatedParameter" variability="fixed"
      description="Unstretched (free) length of each fibre, l_eq - F_pre/k_v">
      <Real unit="m"/></ScalarVariable>
    <!-- 71 --><ScalarVariable name="f_natural" valueReference="202" causality="calculatedParameter" variability="fixed"
      description="Natural frequency of the system linearized about the upright equilibrium (0 when that equilibrium is unstable)">
      <Real unit="Hz"/></ScalarVariable>
    <!-- 72 --><ScalarVariable name="F_static" valueReference="203" causality="calculatedParameter" variability="fixed"
      description="Static tension of each fibre at the upright equilibrium, F_pre + (n_masses + 1)*F_pre_paper (fibre weight neglected)">
      <Real unit="N"/></ScalarVariable>
    <!-- 73 --><ScalarVariable name="der(phi)" valueReference="300" causality="local" variability="continuous"
      description="Derivative of the state phi: the angular velocity omega">
      <Real unit="rad/s" derivative="3"/></ScalarVariable>
    <!-- 74 --><ScalarVariable name="der(omega)" valueReference="301" causality="local" variability="continuous"
      description="Derivative of the state omega: the angular acceleration of the pendulum, eq. 1">
      <Real unit="rad/s2" derivative="4"/></ScalarVariable>
    <!-- The point masses' states fibre<f>.mass[j].{x,y,v_x,v_y} and their derivatives
         (j = 1..n_masses) follow here, generated by build.rs for the n_masses this FMU is built
         with, and after them the ModelStructure, whose dependencies follow from n_masses. -->
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>
