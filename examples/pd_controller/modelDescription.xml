<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="PdController"
  guid="{f72982c9-0343-4eba-a1d4-c0bec74ed84d}"
  description="PD law with actuator saturation, x = clamp(-(Kp*phi + Kd*omega), -x_max, x_max), that stabilises FibrePendulum through its input x (the anchors' common displacement); the gains are designed from the pendulum's linearised model (docs/examples.md, section Closed loop)"
  author="FibrePendulum developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="FibrePendulum fmu-build"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="PdController"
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
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="m/rad"><BaseUnit m="1" rad="-1"/></Unit>
    <Unit name="m.s/rad"><BaseUnit m="1" s="1" rad="-1"/></Unit>
  </UnitDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="Errors: misuse of the API, invalid values"/>
    <Category name="logStatusDiscard" description="Steps that could not be completed (none: the law is algebraic)"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logEvents" description="Life cycle: instantiation, initialization, reset, termination"/>
    <Category name="logCalls" description="Every FMI function call with its arguments (verbose; enabled only through fmi2SetDebugLogging, not by loggingOn)"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="2" tolerance="1e-4" stepSize="1e-3"/>

  <ModelVariables>
    <!-- 1 --><ScalarVariable name="phi" valueReference="0" causality="input" variability="continuous"
      description="Measured pendulum angle from the upright vertical (FibrePendulum's output phi)">
      <Real unit="rad" displayUnit="deg" start="0"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="omega" valueReference="1" causality="input" variability="continuous"
      description="Measured angular velocity of the pendulum (FibrePendulum's output omega)">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="x" valueReference="2" causality="output" variability="continuous"
      description="Commanded common displacement of the anchors (FibrePendulum's input x): clamp(-(Kp*phi + Kd*omega), -x_max, x_max)">
      <Real unit="m"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="Kp" valueReference="10" causality="parameter" variability="fixed"
      description="Proportional gain; start: placed poles (damping ratio 0.7, 2 % settling time 0.15 s) for the paper's pendulum">
      <Real unit="m/rad" start="0.3314664015212004"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="Kd" valueReference="11" causality="parameter" variability="fixed"
      description="Derivative gain; start: as for Kp">
      <Real unit="m.s/rad" start="0.038969949983865756"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="x_max" valueReference="12" causality="parameter" variability="fixed"
      description="Actuator limit: the command is clamped to |x| &lt;= x_max (must be &gt; 0)">
      <Real unit="m" start="0.05" min="0"/></ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies="1 2"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="1 2 4 5 6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
