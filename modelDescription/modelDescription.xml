<?xml version="1.0" encoding="UTF-8"?>
<!--
  The source of the FMU interface: the one description of the model from which build.rs
  generates both model descriptions and the Rust variable table (build/interface.rs).
  It is not itself a model description. Its header (up to <ModelVariables>) is the FMI 2.0
  one; its ModelVariables are in the order of the FMI 3.0 description and hold
  - ScalarVariable: a scalar, as in FMI 2.0 (the FMI 3.0 description maps Real, Integer,
    Boolean to Float64, Int32, Boolean); `derivative` names the state; `only="fmi3"`: a
    variable of the FMI 3.0 description only; fmi3Type, fmi3Causality, fmi3Description: what
    the FMI 3.0 description declares instead;
  - Array: an FMI 3.0 array variable of dimension `n_masses` (the structural parameter):
    the quantity `quantity` (x, y, v_x, v_y, elongation) of the point masses of fibre `fibre`,
    or with `derivative` the time derivative of the array it names. Its FMI 2.0 flattening
    for the build's n_masses is declared in it: Masses, the scalars of the point masses
    j = 1..n_masses (value reference valueReference + stride (j - 1)), which build.rs appends
    after all other scalars, per fibre, per mass, per array; Grid, the `size` points of the
    fibre's fixed grid (src/physics/fibre_grid.rs; valueReference + stride (i - 1)), in its
    place. An array without either (the elongations) is the FMI 2.0 event indicators.
  - ModelStructure is generated (model-structure crate: chains, outputs, calculated
    parameters).
-->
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
    <ScalarVariable name="time" valueReference="999" causality="independent" variability="continuous" only="fmi3"
      description="Simulation time">
      <Real unit="s"/></ScalarVariable>
    <ScalarVariable name="x" valueReference="0" causality="input" variability="continuous"
      description="Common displacement of both fibre anchors B and C along the horizontal axis, added to the harmonic excitation (driven by a controller; 0 for the paper's cases)">
      <Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="psi" valueReference="1" causality="input" variability="continuous"
      description="Phase shift of the harmonic excitation of anchor C against anchor B (0: the paper's symmetric excitation)">
      <Real unit="rad" displayUnit="deg" start="0"/></ScalarVariable>
    <ScalarVariable name="phi" valueReference="10" causality="output" variability="continuous"
      description="Pendulum angle from the upright vertical, positive towards anchor B (continuous state)">
      <Real unit="rad" displayUnit="deg" nominal="1"/></ScalarVariable>
    <ScalarVariable name="omega" valueReference="11" causality="output" variability="continuous"
      description="Angular velocity of the pendulum, d(phi)/dt (continuous state; nominal: the order of the paper's swing, 0.35 rad at 5 Hz)">
      <Real unit="rad/s" displayUnit="deg/s" nominal="10"/></ScalarVariable>
    <ScalarVariable name="F_v1" valueReference="12" causality="output" variability="continuous"
      description="Force of fibre 1 (to anchor B) on the pendulum at D, eq. 2 (zero when slack)">
      <Real unit="N"/></ScalarVariable>
    <ScalarVariable name="F_v2" valueReference="13" causality="output" variability="continuous"
      description="Force of fibre 2 (to anchor C) on the pendulum at D, eq. 2 (zero when slack)">
      <Real unit="N"/></ScalarVariable>
    <ScalarVariable name="l_v1" valueReference="14" causality="output" variability="continuous"
      description="Length of fibre 1, distance D-B, eq. 3">
      <Real unit="m"/></ScalarVariable>
    <ScalarVariable name="l_v2" valueReference="15" causality="output" variability="continuous"
      description="Length of fibre 2, distance D-C, eq. 3">
      <Real unit="m"/></ScalarVariable>
    <ScalarVariable name="x_B" valueReference="16" causality="output" variability="continuous"
      description="Displacement of anchor B: x + x0*sin(2*pi*f*t)">
      <Real unit="m"/></ScalarVariable>
    <ScalarVariable name="x_C" valueReference="17" causality="output" variability="continuous"
      description="Displacement of anchor C: x + x0*sin(2*pi*f*t + psi)">
      <Real unit="m"/></ScalarVariable>
    <Array name="fibre1.x" valueReference="20" causality="output" fibre="1" quantity="x" unit="m"
      description="X coordinates of the point masses 1..n_masses of fibre 1, counted from D towards anchor B (continuous states; fibre points as outputs); empty for n_masses = 0 (massless fibres)">
      <Grid size="10" name="fibre1.x[{i}]" valueReference="20" stride="1" causality="output"
        description="x coordinate of the point of fibre 1 at the fraction {i}/11 of its segments from D towards B (with n_masses = 10: point mass {i})"/>
      <Masses name="fibre1.mass[{j}].x" valueReference="1010" stride="10" nominal="1"
        description="x coordinate of point mass {j} of fibre 1, counted from D towards B (continuous state)"/>
    </Array>
    <Array name="fibre1.y" valueReference="30" causality="output" fibre="1" quantity="y" unit="m"
      description="Y coordinates of the point masses 1..n_masses of fibre 1, counted from D towards anchor B (continuous states; fibre points as outputs); empty for n_masses = 0 (massless fibres)">
      <Grid size="10" name="fibre1.y[{i}]" valueReference="30" stride="1" causality="output"
        description="y coordinate of the point of fibre 1 at the fraction {i}/11 of its segments from D towards B (with n_masses = 10: point mass {i})"/>
      <Masses name="fibre1.mass[{j}].y" valueReference="1011" stride="10" nominal="1"
        description="y coordinate of point mass {j} of fibre 1, counted from D towards B (continuous state)"/>
    </Array>
    <Array name="fibre2.x" valueReference="40" causality="output" fibre="2" quantity="x" unit="m"
      description="X coordinates of the point masses 1..n_masses of fibre 2, counted from D towards anchor C (continuous states; fibre points as outputs); empty for n_masses = 0 (massless fibres)">
      <Grid size="10" name="fibre2.x[{i}]" valueReference="40" stride="1" causality="output"
        description="x coordinate of the point of fibre 2 at the fraction {i}/11 of its segments from D towards C (with n_masses = 10: point mass {i})"/>
      <Masses name="fibre2.mass[{j}].x" valueReference="2010" stride="10" nominal="1"
        description="x coordinate of point mass {j} of fibre 2, counted from D towards C (continuous state)"/>
    </Array>
    <Array name="fibre2.y" valueReference="50" causality="output" fibre="2" quantity="y" unit="m"
      description="Y coordinates of the point masses 1..n_masses of fibre 2, counted from D towards anchor C (continuous states; fibre points as outputs); empty for n_masses = 0 (massless fibres)">
      <Grid size="10" name="fibre2.y[{i}]" valueReference="50" stride="1" causality="output"
        description="y coordinate of the point of fibre 2 at the fraction {i}/11 of its segments from D towards C (with n_masses = 10: point mass {i})"/>
      <Masses name="fibre2.mass[{j}].y" valueReference="2011" stride="10" nominal="1"
        description="y coordinate of point mass {j} of fibre 2, counted from D towards C (continuous state)"/>
    </Array>
    <ScalarVariable name="l" valueReference="100" causality="parameter" variability="fixed"
      description="Pendulum length">
      <Real unit="m" start="1" min="0"/></ScalarVariable>
    <ScalarVariable name="a" valueReference="101" causality="parameter" variability="fixed"
      description="Horizontal distance of each anchor (B, C) from the pivot A">
      <Real unit="m" start="1.2" min="0"/></ScalarVariable>
    <ScalarVariable name="d" valueReference="102" causality="parameter" variability="fixed"
      description="Distance from the pivot A to the fibre attachment D on the pendulum (d &lt;= l)">
      <Real unit="m" start="0.75" min="0"/></ScalarVariable>
    <ScalarVariable name="I_A" valueReference="103" causality="parameter" variability="fixed"
      description="Moment of inertia of the pendulum about the pivot A">
      <Real unit="kg.m2" start="3.288" min="0"/></ScalarVariable>
    <ScalarVariable name="m" valueReference="104" causality="parameter" variability="fixed"
      description="Pendulum mass (centre of mass at l/2)">
      <Real unit="kg" start="9.864" min="0"/></ScalarVariable>
    <ScalarVariable name="g" valueReference="105" causality="parameter" variability="fixed"
      description="Gravitational acceleration">
      <Real unit="m/s2" start="9.81" min="0"/></ScalarVariable>
    <ScalarVariable name="k_v" valueReference="106" causality="parameter" variability="fixed"
      description="Axial stiffness of one fibre">
      <Real unit="N/m" start="8264" min="0"/></ScalarVariable>
    <ScalarVariable name="b_v" valueReference="107" causality="parameter" variability="fixed"
      description="Axial damping coefficient of one fibre (paper: 5e-4*k_v)">
      <Real unit="N.s/m" start="4.132" min="0"/></ScalarVariable>
    <ScalarVariable name="F_pre" valueReference="108" causality="parameter" variability="fixed"
      description="Preload: static tension of each fibre at the upright equilibrium (x = 0), sets l_v0 = l_eq - F_pre/k_v">
      <Real unit="N" start="0" min="0"/></ScalarVariable>
    <ScalarVariable name="x0" valueReference="109" causality="parameter" variability="tunable"
      description="Amplitude of the harmonic excitation of the anchors, eq. 4">
      <Real unit="m" start="0.02"/></ScalarVariable>
    <ScalarVariable name="f" valueReference="110" causality="parameter" variability="tunable"
      description="Frequency of the harmonic excitation of the anchors, eq. 4">
      <Real unit="Hz" start="5" min="0"/></ScalarVariable>
    <ScalarVariable name="phi_start" valueReference="111" causality="parameter" variability="fixed"
      description="Pendulum angle at the start time">
      <Real unit="rad" displayUnit="deg" start="0"/></ScalarVariable>
    <ScalarVariable name="omega_start" valueReference="112" causality="parameter" variability="fixed"
      description="Angular velocity of the pendulum at the start time">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/></ScalarVariable>
    <ScalarVariable name="n_masses" valueReference="120" causality="parameter" variability="fixed"
      fmi3Type="UInt64" fmi3Causality="structuralParameter"
      fmi3Description="Point masses per fibre (0: the massless-fibre model of eqs. 1-4). A structural parameter, set in Configuration Mode: it sizes the arrays fibre&lt;f&gt;.x ... fibre&lt;f&gt;.elongation, the continuous states (8 n_masses + 2) and the event indicators (2 n_masses + 2), in Model Exchange and Co-Simulation"
      description="Point masses per fibre (0: the massless-fibre model of eqs. 1-4). Fixes the number of continuous states (8 n_masses + 2) and of event indicators (2 n_masses + 2): Model Exchange accepts only the start value this FMU was built with (fmu-build --n-masses N builds another), Co-Simulation any value in range">
      <Integer start="10" min="0" max="50"/></ScalarVariable>
    <ScalarVariable name="m_v" valueReference="113" causality="parameter" variability="fixed"
      description="Mass of one fibre, shared equally by its n_masses point masses (paper: 0.003846 carbon, 0.017783 steel wire, 0.17783, 1.269)">
      <Real unit="kg" start="0.017783" min="0"/></ScalarVariable>
    <ScalarVariable name="F_pre_paper" valueReference="114" causality="parameter" variability="fixed"
      description="Preload in the convention that reproduces the paper's preload results: each of the n_masses + 1 segment springs is shortened by F_pre_paper/k_v, a static tension of (n_masses + 1)*F_pre_paper. Adds to F_pre">
      <Real unit="N" start="0" min="0"/></ScalarVariable>
    <ScalarVariable name="clamp_force" valueReference="121" causality="parameter" variability="fixed"
      description="If true, a fibre (segment) force is clamped at zero where the damping term of eq. 2 would make it negative (push); false: eq. 2 as in the paper">
      <Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="solver" valueReference="122" causality="parameter" variability="fixed"
      description="Integration method: 0 automatic (the faster for the fibres' stiffness and the tolerance), 1 Dormand-Prince 5(4) (explicit), 2 Rodas4 (stiff, banded Jacobian)">
      <Integer start="0" min="0" max="2"/></ScalarVariable>
    <ScalarVariable name="l_eq" valueReference="200" causality="calculatedParameter" variability="fixed"
      description="Fibre length at the upright equilibrium, sqrt(a^2 + d^2)">
      <Real unit="m"/></ScalarVariable>
    <ScalarVariable name="l_v0" valueReference="201" causality="calculatedParameter" variability="fixed"
      description="Unstretched (free) length of each fibre, l_eq - F_pre/k_v">
      <Real unit="m"/></ScalarVariable>
    <ScalarVariable name="f_natural" valueReference="202" causality="calculatedParameter" variability="fixed"
      description="Natural frequency of the system linearized about the upright equilibrium (0 when that equilibrium is unstable)">
      <Real unit="Hz"/></ScalarVariable>
    <ScalarVariable name="F_static" valueReference="203" causality="calculatedParameter" variability="fixed"
      description="Static tension of each fibre at the upright equilibrium, F_pre + (n_masses + 1)*F_pre_paper (fibre weight neglected)">
      <Real unit="N"/></ScalarVariable>
    <ScalarVariable name="der(phi)" valueReference="300" causality="local" variability="continuous"
      description="Derivative of the state phi: the angular velocity omega">
      <Real unit="rad/s" derivative="phi"/></ScalarVariable>
    <ScalarVariable name="der(omega)" valueReference="301" causality="local" variability="continuous"
      description="Derivative of the state omega: the angular acceleration of the pendulum, eq. 1">
      <Real unit="rad/s2" derivative="omega"/></ScalarVariable>
    <Array name="fibre1.v_x" valueReference="1002" fibre="1" quantity="v_x" unit="m/s" nominal="10"
      description="Velocities along x of the point masses 1..n_masses of fibre 1, counted from D towards anchor B (continuous states); empty for n_masses = 0 (massless fibres)">
      <Masses name="fibre1.mass[{j}].v_x" valueReference="1012" stride="10" nominal="10"
        description="velocity along x of point mass {j} of fibre 1, counted from D towards B (continuous state)"/>
    </Array>
    <Array name="fibre1.v_y" valueReference="1003" fibre="1" quantity="v_y" unit="m/s" nominal="10"
      description="Velocities along y of the point masses 1..n_masses of fibre 1, counted from D towards anchor B (continuous states); empty for n_masses = 0 (massless fibres)">
      <Masses name="fibre1.mass[{j}].v_y" valueReference="1013" stride="10" nominal="10"
        description="velocity along y of point mass {j} of fibre 1, counted from D towards B (continuous state)"/>
    </Array>
    <Array name="der(fibre1.x)" valueReference="1004" fibre="1" derivative="fibre1.x" unit="m/s"
      description="Derivatives of the x coordinates of the point masses 1..n_masses of fibre 1, counted from D towards anchor B; empty for n_masses = 0 (massless fibres)">
      <Masses name="der(fibre1.mass[{j}].x)" valueReference="1014" stride="10"
        description="Derivative of the x coordinate of point mass {j} of fibre 1"/>
    </Array>
    <Array name="der(fibre1.y)" valueReference="1005" fibre="1" derivative="fibre1.y" unit="m/s"
      description="Derivatives of the y coordinates of the point masses 1..n_masses of fibre 1, counted from D towards anchor B; empty for n_masses = 0 (massless fibres)">
      <Masses name="der(fibre1.mass[{j}].y)" valueReference="1015" stride="10"
        description="Derivative of the y coordinate of point mass {j} of fibre 1"/>
    </Array>
    <Array name="der(fibre1.v_x)" valueReference="1006" fibre="1" derivative="fibre1.v_x" unit="m/s2"
      description="Derivatives of the velocities along x of the point masses 1..n_masses of fibre 1, counted from D towards anchor B; empty for n_masses = 0 (massless fibres)">
      <Masses name="der(fibre1.mass[{j}].v_x)" valueReference="1016" stride="10"
        description="Derivative of the velocity along x of point mass {j} of fibre 1"/>
    </Array>
    <Array name="der(fibre1.v_y)" valueReference="1007" fibre="1" derivative="fibre1.v_y" unit="m/s2"
      description="Derivatives of the velocities along y of the point masses 1..n_masses of fibre 1, counted from D towards anchor B; empty for n_masses = 0 (massless fibres)">
      <Masses name="der(fibre1.mass[{j}].v_y)" valueReference="1017" stride="10"
        description="Derivative of the velocity along y of point mass {j} of fibre 1"/>
    </Array>
    <Array name="fibre2.v_x" valueReference="2002" fibre="2" quantity="v_x" unit="m/s" nominal="10"
      description="Velocities along x of the point masses 1..n_masses of fibre 2, counted from D towards anchor C (continuous states); empty for n_masses = 0 (massless fibres)">
      <Masses name="fibre2.mass[{j}].v_x" valueReference="2012" stride="10" nominal="10"
        description="velocity along x of point mass {j} of fibre 2, counted from D towards C (continuous state)"/>
    </Array>
    <Array name="fibre2.v_y" valueReference="2003" fibre="2" quantity="v_y" unit="m/s" nominal="10"
      description="Velocities along y of the point masses 1..n_masses of fibre 2, counted from D towards anchor C (continuous states); empty for n_masses = 0 (massless fibres)">
      <Masses name="fibre2.mass[{j}].v_y" valueReference="2013" stride="10" nominal="10"
        description="velocity along y of point mass {j} of fibre 2, counted from D towards C (continuous state)"/>
    </Array>
    <Array name="der(fibre2.x)" valueReference="2004" fibre="2" derivative="fibre2.x" unit="m/s"
      description="Derivatives of the x coordinates of the point masses 1..n_masses of fibre 2, counted from D towards anchor C; empty for n_masses = 0 (massless fibres)">
      <Masses name="der(fibre2.mass[{j}].x)" valueReference="2014" stride="10"
        description="Derivative of the x coordinate of point mass {j} of fibre 2"/>
    </Array>
    <Array name="der(fibre2.y)" valueReference="2005" fibre="2" derivative="fibre2.y" unit="m/s"
      description="Derivatives of the y coordinates of the point masses 1..n_masses of fibre 2, counted from D towards anchor C; empty for n_masses = 0 (massless fibres)">
      <Masses name="der(fibre2.mass[{j}].y)" valueReference="2015" stride="10"
        description="Derivative of the y coordinate of point mass {j} of fibre 2"/>
    </Array>
    <Array name="der(fibre2.v_x)" valueReference="2006" fibre="2" derivative="fibre2.v_x" unit="m/s2"
      description="Derivatives of the velocities along x of the point masses 1..n_masses of fibre 2, counted from D towards anchor C; empty for n_masses = 0 (massless fibres)">
      <Masses name="der(fibre2.mass[{j}].v_x)" valueReference="2016" stride="10"
        description="Derivative of the velocity along x of point mass {j} of fibre 2"/>
    </Array>
    <Array name="der(fibre2.v_y)" valueReference="2007" fibre="2" derivative="fibre2.v_y" unit="m/s2"
      description="Derivatives of the velocities along y of the point masses 1..n_masses of fibre 2, counted from D towards anchor C; empty for n_masses = 0 (massless fibres)">
      <Masses name="der(fibre2.mass[{j}].v_y)" valueReference="2017" stride="10"
        description="Derivative of the velocity along y of point mass {j} of fibre 2"/>
    </Array>
    <ScalarVariable name="fibre1.elongation_D" valueReference="1008" causality="local" variability="continuous" only="fmi3" fibre="1" quantity="elongation"
      description="Event indicator of the segment of fibre 1 at D (to point mass 1, or to anchor B for n_masses = 0): the elongation l - l0 shifted by the switching hysteresis of 1e-11 m towards the segment's branch (+ while taut, - while slack; Model Exchange switches it where this changes sign, eq. 2)">
      <Real unit="m"/></ScalarVariable>
    <Array name="fibre1.elongation" valueReference="1009" fibre="1" quantity="elongation" unit="m"
      description="Event indicators of the segments of fibre 1 from point mass j to the next node towards anchor B: the elongation l - l0 shifted by the switching hysteresis of 1e-11 m towards the segment's branch (+ while taut, - while slack; Model Exchange switches it where this changes sign, eq. 2); empty for n_masses = 0"/>
    <ScalarVariable name="fibre2.elongation_D" valueReference="2008" causality="local" variability="continuous" only="fmi3" fibre="2" quantity="elongation"
      description="Event indicator of the segment of fibre 2 at D (to point mass 1, or to anchor C for n_masses = 0): the elongation l - l0 shifted by the switching hysteresis of 1e-11 m towards the segment's branch (+ while taut, - while slack; Model Exchange switches it where this changes sign, eq. 2)">
      <Real unit="m"/></ScalarVariable>
    <Array name="fibre2.elongation" valueReference="2009" fibre="2" quantity="elongation" unit="m"
      description="Event indicators of the segments of fibre 2 from point mass j to the next node towards anchor C: the elongation l - l0 shifted by the switching hysteresis of 1e-11 m towards the segment's branch (+ while taut, - while slack; Model Exchange switches it where this changes sign, eq. 2); empty for n_masses = 0"/>
  </ModelVariables>
</fmiModelDescription>
