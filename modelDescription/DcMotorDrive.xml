<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="DcMotorDrive" guid="{c4b01ef7-f282-2672-e2b1-f0d455cc7342}" description="Battery-fed coreless DC motor with gearbox driving the flapping-wing crank (FAULHABER 1524 T 003 SR, 45:1 at 70 %, 1S 240 mAh LiPo; average-value PWM, inductance neglected); OCV table fixed at its sourced default" version="0.1.0" license="MIT OR Apache-2.0" generationTool="dc-motor-drive-fmu 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="DcMotorDrive" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="DcMotorDrive" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="A.h">
      <BaseUnit s="1" A="1" factor="3600"/>
      <DisplayUnit name="mA.h" factor="1000"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/A">
      <BaseUnit kg="1" m="2" s="-2" A="-1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
      <DisplayUnit name="g.cm2" factor="10000000"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Informational messages: initialisation, steps, resets"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that return fmi2Discard (failed integration)"/>
    <Category name="logStatusError" description="Calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Calls that return fmi2Fatal (a caught panic)"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="5" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="batteryCells" valueReference="100" description="Battery cells in series (pack open-circuit voltage = cells x the cell OCV table)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="100" start="1"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="batteryCapacity" valueReference="0" description="Battery capacity C (1S 240 mAh LiPo)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="A.h" displayUnit="mA.h" min="2.2250738585072014e-308" max="1000" start="0.24"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="batteryResistance" valueReference="1" description="Internal resistance of the whole pack R_b" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" min="2.2250738585072014e-308" max="100" start="0.08"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="socStart" valueReference="2" description="State of charge at the start time, in [0, 1]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="1"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="torqueConstant" valueReference="3" description="Motor torque constant k_t = back-EMF constant k_e (FAULHABER 1524 T 003 SR)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/A" min="2.2250738585072014e-308" max="10" start="0.00267"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="motorResistance" valueReference="4" description="Motor terminal resistance R_m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" min="2.2250738585072014e-308" max="1000" start="1.1"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="noLoadCurrent" valueReference="5" description="Motor no-load current I0 (friction torque k_t*I0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="A" min="0" max="100" start="0.03"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="rotorInertia" valueReference="6" description="Motor rotor inertia J_rotor (not in the equations: set the vehicle&apos;s driveInertia to reflectedInertia)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" max="1" start="5.3e-8"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="gearRatio" valueReference="7" description="Gear ratio N: motorSpeed = N*crankSpeed" causality="parameter" variability="fixed" initial="exact">
      <Real min="2.2250738585072014e-308" max="10000" start="45"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="gearEfficiency" valueReference="8" description="Gear efficiency eta, in (0, 1]" causality="parameter" variability="fixed" initial="exact">
      <Real min="2.2250738585072014e-308" max="1" start="0.7"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="frictionSmoothingSpeed" valueReference="9" description="Speed scale w_s of the smooth Coulomb friction k_t*I0*tanh(motorSpeed/w_s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="rpm" min="2.2250738585072014e-308" max="100000" start="11.100294042683934"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="cutoffVoltage" valueReference="10" description="Discharge cut-off voltage of one cell: the drive opens its bridge (no current, no motor torque) when the loaded battery voltage would fall below batteryCells*cutoffVoltage, or the battery is empty; 0 disables the voltage limit" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0" max="5" start="3"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="crankSpeed" valueReference="20" description="Crank speed (from the vehicle); held over a communication step, or extrapolated linearly after fmi2SetRealInputDerivatives" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm" start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="throttle" valueReference="21" description="Throttle = PWM duty cycle, clamped to [0, 1]; start: 22 rad/s (3.5 Hz) at the vehicle&apos;s mean load on a fresh battery" causality="input" variability="continuous">
      <Real min="0" max="1" start="0.843"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="crankTorque" valueReference="30" description="Torque the drive applies to the crank (connect to the vehicle&apos;s crankTorque)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="motorCurrent" valueReference="31" description="Motor (armature) current i_m; negative when generating" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="batteryCurrent" valueReference="32" description="Battery current i_b = duty*i_m; negative when charging" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="batteryVoltage" valueReference="33" description="Battery terminal voltage V_oc - R_b*i_b" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="openCircuitVoltage" valueReference="34" description="Battery open-circuit voltage V_oc(stateOfCharge)" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="motorVoltage" valueReference="35" description="Average motor terminal voltage duty*batteryVoltage" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="motorSpeed" valueReference="36" description="Motor speed gearRatio*crankSpeed" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="reflectedInertia" valueReference="37" description="Rotor inertia reflected to the crank gearRatio^2*rotorInertia: set the vehicle&apos;s driveInertia to it" causality="output" variability="continuous" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="duty" valueReference="38" description="PWM duty cycle used: throttle clamped to [0, 1]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="chemicalPower" valueReference="39" description="Chemical power of the battery V_oc*i_b = der(batteryEnergy)" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="shaftPower" valueReference="40" description="Mechanical power delivered to the crank crankTorque*crankSpeed = der(shaftWork)" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="lossPower" valueReference="41" description="Total loss: battery + copper + friction + gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="driveCutOff" valueReference="42" description="1 while the battery protection has opened the bridge (battery empty or below the cut-off voltage while discharging, or full while regenerating): no current, no motor torque; else 0" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="stateOfCharge" valueReference="50" description="Battery state of charge, in [0, 1] (0 empty, 1 full; the battery protection stops discharge at 0 and charge at 1, and the output is clamped against the integrator&apos;s overshoot at those ends)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="batteryEnergy" valueReference="51" description="Chemical energy drawn from the battery since the start, integral of V_oc*i_b" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="batteryLoss" valueReference="52" description="Energy lost in the battery resistance, integral of R_b*i_b^2" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="copperLoss" valueReference="53" description="Energy lost in the motor winding, integral of R_m*i_m^2" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="frictionLoss" valueReference="54" description="Energy lost in motor friction, integral of friction torque x motorSpeed" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="gearLoss" valueReference="55" description="Energy lost in the gearbox" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="shaftWork" valueReference="56" description="Work delivered to the crank, integral of crankTorque*crankSpeed" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="der(stateOfCharge)" valueReference="80" description="Derivative of stateOfCharge: -batteryCurrent/(3600*batteryCapacity)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="28"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="der(batteryEnergy)" valueReference="81" description="Derivative of batteryEnergy: chemicalPower" causality="local" variability="continuous" initial="calculated">
      <Real unit="W" derivative="29"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="der(batteryLoss)" valueReference="82" description="Derivative of batteryLoss: R_b*i_b^2" causality="local" variability="continuous" initial="calculated">
      <Real unit="W" derivative="30"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="der(copperLoss)" valueReference="83" description="Derivative of copperLoss: R_m*i_m^2" causality="local" variability="continuous" initial="calculated">
      <Real unit="W" derivative="31"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="der(frictionLoss)" valueReference="84" description="Derivative of frictionLoss: friction torque x motorSpeed" causality="local" variability="continuous" initial="calculated">
      <Real unit="W" derivative="32"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="der(gearLoss)" valueReference="85" description="Derivative of gearLoss: gear loss power" causality="local" variability="continuous" initial="calculated">
      <Real unit="W" derivative="33"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="der(shaftWork)" valueReference="86" description="Derivative of shaftWork: shaftPower" causality="local" variability="continuous" initial="calculated">
      <Real unit="W" derivative="34"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="15" dependencies="13 14 28"/>
      <Unknown index="16" dependencies="13 14 28"/>
      <Unknown index="17" dependencies="13 14 28"/>
      <Unknown index="18" dependencies="13 14 28"/>
      <Unknown index="19" dependencies="28"/>
      <Unknown index="20" dependencies="13 14 28"/>
      <Unknown index="21" dependencies="13"/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies="14"/>
      <Unknown index="24" dependencies="13 14 28"/>
      <Unknown index="25" dependencies="13 14 28"/>
      <Unknown index="26" dependencies="13 14 28"/>
      <Unknown index="27" dependencies="13 14 28"/>
      <Unknown index="28" dependencies="28"/>
      <Unknown index="29" dependencies="29"/>
      <Unknown index="30" dependencies="30"/>
      <Unknown index="31" dependencies="31"/>
      <Unknown index="32" dependencies="32"/>
      <Unknown index="33" dependencies="33"/>
      <Unknown index="34" dependencies="34"/>
    </Outputs>
    <Derivatives>
      <Unknown index="35" dependencies="13 14 28"/>
      <Unknown index="36" dependencies="13 14 28"/>
      <Unknown index="37" dependencies="13 14 28"/>
      <Unknown index="38" dependencies="13 14 28"/>
      <Unknown index="39" dependencies="13 14 28"/>
      <Unknown index="40" dependencies="13 14 28"/>
      <Unknown index="41" dependencies="13 14 28"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="22" dependencies="8 9"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="28" dependencies="4"/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
