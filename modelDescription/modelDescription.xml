<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="FibrePendulum"
  guid="{f8a3c54a-88de-4b56-ae9e-8b60b30f5784}"
  description="Inverted pendulum held upright and driven by two tension-only fibres with kinematic excitation of their anchors (massless-fibre model, eqs. 1-4 of the seed paper)"
  author="FibrePendulum developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="FibrePendulum fmu-build"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="FibrePendulum"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="false"
    canSerializeFMUstate="false"
    providesDirectionalDerivative="false"/>

  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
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
      description="Pendulum angle from the upright vertical, positive towards anchor B">
      <Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="omega" valueReference="11" causality="output" variability="continuous"
      description="Angular velocity of the pendulum, d(phi)/dt">
      <Real unit="rad/s" displayUnit="deg/s"/></ScalarVariable>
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

    <!-- 11 --><ScalarVariable name="l" valueReference="100" causality="parameter" variability="fixed"
      description="Pendulum length">
      <Real unit="m" start="1" min="0"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="a" valueReference="101" causality="parameter" variability="fixed"
      description="Horizontal distance of each anchor (B, C) from the pivot A">
      <Real unit="m" start="1.2" min="0"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="d" valueReference="102" causality="parameter" variability="fixed"
      description="Distance from the pivot A to the fibre attachment D on the pendulum (d &lt;= l)">
      <Real unit="m" start="0.75" min="0"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="I_A" valueReference="103" causality="parameter" variability="fixed"
      description="Moment of inertia of the pendulum about the pivot A">
      <Real unit="kg.m2" start="3.288" min="0"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="m" valueReference="104" causality="parameter" variability="fixed"
      description="Pendulum mass (centre of mass at l/2)">
      <Real unit="kg" start="9.864" min="0"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="g" valueReference="105" causality="parameter" variability="fixed"
      description="Gravitational acceleration">
      <Real unit="m/s2" start="9.81" min="0"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="k_v" valueReference="106" causality="parameter" variability="fixed"
      description="Axial stiffness of one fibre">
      <Real unit="N/m" start="8264" min="0"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="b_v" valueReference="107" causality="parameter" variability="fixed"
      description="Axial damping coefficient of one fibre (paper: 5e-4*k_v)">
      <Real unit="N.s/m" start="4.132" min="0"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="F_pre" valueReference="108" causality="parameter" variability="fixed"
      description="Preload: static tension of each fibre at the upright equilibrium (x = 0), sets l_v0 = l_eq - F_pre/k_v">
      <Real unit="N" start="0" min="0"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="x0" valueReference="109" causality="parameter" variability="tunable"
      description="Amplitude of the harmonic excitation of the anchors, eq. 4">
      <Real unit="m" start="0.02"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="f" valueReference="110" causality="parameter" variability="tunable"
      description="Frequency of the harmonic excitation of the anchors, eq. 4">
      <Real unit="Hz" start="5" min="0"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="phi_start" valueReference="111" causality="parameter" variability="fixed"
      description="Pendulum angle at the start time">
      <Real unit="rad" displayUnit="deg" start="0"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="omega_start" valueReference="112" causality="parameter" variability="fixed"
      description="Angular velocity of the pendulum at the start time">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/></ScalarVariable>

    <!-- 24 --><ScalarVariable name="l_eq" valueReference="200" causality="calculatedParameter" variability="fixed"
      description="Fibre length at the upright equilibrium, sqrt(a^2 + d^2)">
      <Real unit="m"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="l_v0" valueReference="201" causality="calculatedParameter" variability="fixed"
      description="Unstretched (free) length of each fibre, l_eq - F_pre/k_v">
      <Real unit="m"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="f_natural" valueReference="202" causality="calculatedParameter" variability="fixed"
      description="Natural frequency of the system linearized about the upright equilibrium (0 when that equilibrium is unstable)">
      <Real unit="Hz"/></ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies="1"/>
      <Unknown index="6" dependencies="1 2"/>
      <Unknown index="7" dependencies="1"/>
      <Unknown index="8" dependencies="1 2"/>
      <Unknown index="9" dependencies="1"/>
      <Unknown index="10" dependencies="1 2"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="22"/>
      <Unknown index="4" dependencies="23"/>
      <Unknown index="5" dependencies="1 12 13 17 18 19 20 21 22 23"/>
      <Unknown index="6" dependencies="1 2 12 13 17 18 19 20 21 22 23"/>
      <Unknown index="7" dependencies="1 12 13 20 21 22"/>
      <Unknown index="8" dependencies="1 2 12 13 20 21 22"/>
      <Unknown index="9" dependencies="1 20 21"/>
      <Unknown index="10" dependencies="1 2 20 21"/>
      <Unknown index="24" dependencies="12 13"/>
      <Unknown index="25" dependencies="12 13 17 19"/>
      <Unknown index="26" dependencies="11 12 13 14 15 16 17 19"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
