<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="DcMotorDrive" instantiationToken="{a730eea8-a437-f2b4-7ca9-c01fa4b3db52}" description="Battery-fed coreless DC motor with gearbox driving the flapping-wing crank (FAULHABER 1524 T 003 SR, 45:1 at 70 %, 1S 240 mAh LiPo; average-value PWM, inductance neglected); OCV table fixed at its sourced default" version="0.1.0" license="MIT OR Apache-2.0" generationTool="dc-motor-drive-fmu 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="DcMotorDrive" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="DcMotorDrive" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
  <TypeDefinitions>
    <Float64Type name="AngularVelocity.rpm" quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    <Float64Type name="Rate" quantity="Rate" unit="1/s"/>
    <Float64Type name="ElectricCurrent" quantity="ElectricCurrent" unit="A"/>
    <Float64Type name="ElectricCharge.mA.h" quantity="ElectricCharge" unit="A.h" displayUnit="mA.h"/>
    <Float64Type name="Voltage" quantity="Voltage" unit="V"/>
    <Float64Type name="Resistance" quantity="Resistance" unit="Ohm"/>
    <Float64Type name="Torque" quantity="Torque" unit="N.m"/>
    <Float64Type name="ElectricalTorqueConstant" quantity="ElectricalTorqueConstant" unit="N.m/A"/>
    <Float64Type name="MomentOfInertia" quantity="MomentOfInertia" unit="kg.m2"/>
    <Float64Type name="MomentOfInertia.g.cm2" quantity="MomentOfInertia" unit="kg.m2" displayUnit="g.cm2"/>
    <Float64Type name="Power" quantity="Power" unit="W"/>
    <Float64Type name="Energy" quantity="Energy" unit="J"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Informational messages: initialisation, steps, resets"/>
    <Category name="logStatusWarning" description="Calls that return fmi3Warning"/>
    <Category name="logStatusDiscard" description="Calls that return fmi3Discard (failed integration)"/>
    <Category name="logStatusError" description="Calls that return fmi3Error"/>
    <Category name="logStatusFatal" description="Calls that return fmi3Fatal (a caught panic)"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="5" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000" description="Simulation time [s]" causality="independent" variability="continuous"/>
    <Int32 name="batteryCells" valueReference="100" description="Battery cells in series (pack open-circuit voltage = cells x the cell OCV table)" causality="parameter" variability="fixed" initial="exact" min="1" max="100" start="1"/>
    <Float64 name="batteryCapacity" valueReference="0" description="Battery capacity C (1S 240 mAh LiPo)" causality="parameter" variability="fixed" initial="exact" declaredType="ElectricCharge.mA.h" min="2.2250738585072014e-308" max="1000" start="0.24"/>
    <Float64 name="batteryResistance" valueReference="1" description="Internal resistance of the whole pack R_b" causality="parameter" variability="fixed" initial="exact" declaredType="Resistance" min="2.2250738585072014e-308" max="100" start="0.08"/>
    <Float64 name="socStart" valueReference="2" description="State of charge at the start time, in [0, 1]" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="1"/>
    <Float64 name="torqueConstant" valueReference="3" description="Motor torque constant k_t = back-EMF constant k_e (FAULHABER 1524 T 003 SR)" causality="parameter" variability="fixed" initial="exact" declaredType="ElectricalTorqueConstant" min="2.2250738585072014e-308" max="10" start="0.00267"/>
    <Float64 name="motorResistance" valueReference="4" description="Motor terminal resistance R_m" causality="parameter" variability="fixed" initial="exact" declaredType="Resistance" min="2.2250738585072014e-308" max="1000" start="1.1"/>
    <Float64 name="noLoadCurrent" valueReference="5" description="Motor no-load current I0 (friction torque k_t*I0)" causality="parameter" variability="fixed" initial="exact" declaredType="ElectricCurrent" min="0" max="100" start="0.03"/>
    <Float64 name="rotorInertia" valueReference="6" description="Motor rotor inertia J_rotor (not in the equations: set the vehicle&apos;s driveInertia to reflectedInertia)" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia.g.cm2" min="0" max="1" start="5.3e-8"/>
    <Float64 name="gearRatio" valueReference="7" description="Gear ratio N: motorSpeed = N*crankSpeed" causality="parameter" variability="fixed" initial="exact" min="2.2250738585072014e-308" max="10000" start="45"/>
    <Float64 name="gearEfficiency" valueReference="8" description="Gear efficiency eta, in (0, 1]" causality="parameter" variability="fixed" initial="exact" min="2.2250738585072014e-308" max="1" start="0.7"/>
    <Float64 name="frictionSmoothingSpeed" valueReference="9" description="Speed scale w_s of the smooth Coulomb friction k_t*I0*tanh(motorSpeed/w_s)" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity.rpm" min="2.2250738585072014e-308" max="100000" start="11.100294042683934"/>
    <Float64 name="cutoffVoltage" valueReference="10" description="Discharge cut-off voltage of one cell: the drive opens its bridge (no current, no motor torque) when the loaded battery voltage would fall below batteryCells*cutoffVoltage, or the battery is empty; 0 disables the voltage limit" causality="parameter" variability="fixed" initial="exact" declaredType="Voltage" min="0" max="5" start="3"/>
    <Float64 name="crankSpeed" valueReference="20" description="Crank speed (from the vehicle); held over a communication step, or extrapolated linearly after fmi2SetRealInputDerivatives" causality="input" variability="continuous" declaredType="AngularVelocity.rpm" start="0"/>
    <Float64 name="throttle" valueReference="21" description="Throttle = PWM duty cycle, clamped to [0, 1]; start: 22 rad/s (3.5 Hz) at the vehicle&apos;s mean load on a fresh battery" causality="input" variability="continuous" min="0" max="1" start="0.843"/>
    <Float64 name="crankTorque" valueReference="30" description="Torque the drive applies to the crank (connect to the vehicle&apos;s crankTorque)" causality="output" variability="continuous" initial="calculated" declaredType="Torque"/>
    <Float64 name="motorCurrent" valueReference="31" description="Motor (armature) current i_m; negative when generating" causality="output" variability="continuous" initial="calculated" declaredType="ElectricCurrent"/>
    <Float64 name="batteryCurrent" valueReference="32" description="Battery current i_b = duty*i_m; negative when charging" causality="output" variability="continuous" initial="calculated" declaredType="ElectricCurrent"/>
    <Float64 name="batteryVoltage" valueReference="33" description="Battery terminal voltage V_oc - R_b*i_b" causality="output" variability="continuous" initial="calculated" declaredType="Voltage"/>
    <Float64 name="openCircuitVoltage" valueReference="34" description="Battery open-circuit voltage V_oc(stateOfCharge)" causality="output" variability="continuous" initial="calculated" declaredType="Voltage"/>
    <Float64 name="motorVoltage" valueReference="35" description="Average motor terminal voltage duty*batteryVoltage" causality="output" variability="continuous" initial="calculated" declaredType="Voltage"/>
    <Float64 name="motorSpeed" valueReference="36" description="Motor speed gearRatio*crankSpeed" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity.rpm"/>
    <Float64 name="reflectedInertia" valueReference="37" description="Rotor inertia reflected to the crank gearRatio^2*rotorInertia: set the vehicle&apos;s driveInertia to it" causality="output" variability="continuous" initial="calculated" declaredType="MomentOfInertia"/>
    <Float64 name="duty" valueReference="38" description="PWM duty cycle used: throttle clamped to [0, 1]" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="chemicalPower" valueReference="39" description="Chemical power of the battery V_oc*i_b = der(batteryEnergy)" causality="output" variability="continuous" initial="calculated" declaredType="Power"/>
    <Float64 name="shaftPower" valueReference="40" description="Mechanical power delivered to the crank crankTorque*crankSpeed = der(shaftWork)" causality="output" variability="continuous" initial="calculated" declaredType="Power"/>
    <Float64 name="lossPower" valueReference="41" description="Total loss: battery + copper + friction + gear" causality="output" variability="continuous" initial="calculated" declaredType="Power"/>
    <Float64 name="driveCutOff" valueReference="42" description="1 while the battery protection has opened the bridge (battery empty or below the cut-off voltage while discharging, or full while regenerating): no current, no motor torque; else 0" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="stateOfCharge" valueReference="50" description="Battery state of charge, in [0, 1] (0 empty, 1 full; the battery protection stops discharge at 0 and charge at 1, and the output is clamped against the integrator&apos;s overshoot at those ends)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="batteryEnergy" valueReference="51" description="Chemical energy drawn from the battery since the start, integral of V_oc*i_b" causality="output" variability="continuous" initial="calculated" declaredType="Energy"/>
    <Float64 name="batteryLoss" valueReference="52" description="Energy lost in the battery resistance, integral of R_b*i_b^2" causality="output" variability="continuous" initial="calculated" declaredType="Energy"/>
    <Float64 name="copperLoss" valueReference="53" description="Energy lost in the motor winding, integral of R_m*i_m^2" causality="output" variability="continuous" initial="calculated" declaredType="Energy"/>
    <Float64 name="frictionLoss" valueReference="54" description="Energy lost in motor friction, integral of friction torque x motorSpeed" causality="output" variability="continuous" initial="calculated" declaredType="Energy"/>
    <Float64 name="gearLoss" valueReference="55" description="Energy lost in the gearbox" causality="output" variability="continuous" initial="calculated" declaredType="Energy"/>
    <Float64 name="shaftWork" valueReference="56" description="Work delivered to the crank, integral of crankTorque*crankSpeed" causality="output" variability="continuous" initial="calculated" declaredType="Energy"/>
    <Float64 name="der(stateOfCharge)" valueReference="80" description="Derivative of stateOfCharge: -batteryCurrent/(3600*batteryCapacity)" causality="local" variability="continuous" initial="calculated" declaredType="Rate" derivative="50"/>
    <Float64 name="der(batteryEnergy)" valueReference="81" description="Derivative of batteryEnergy: chemicalPower" causality="local" variability="continuous" initial="calculated" declaredType="Power" derivative="51"/>
    <Float64 name="der(batteryLoss)" valueReference="82" description="Derivative of batteryLoss: R_b*i_b^2" causality="local" variability="continuous" initial="calculated" declaredType="Power" derivative="52"/>
    <Float64 name="der(copperLoss)" valueReference="83" description="Derivative of copperLoss: R_m*i_m^2" causality="local" variability="continuous" initial="calculated" declaredType="Power" derivative="53"/>
    <Float64 name="der(frictionLoss)" valueReference="84" description="Derivative of frictionLoss: friction torque x motorSpeed" causality="local" variability="continuous" initial="calculated" declaredType="Power" derivative="54"/>
    <Float64 name="der(gearLoss)" valueReference="85" description="Derivative of gearLoss: gear loss power" causality="local" variability="continuous" initial="calculated" declaredType="Power" derivative="55"/>
    <Float64 name="der(shaftWork)" valueReference="86" description="Derivative of shaftWork: shaftPower" causality="local" variability="continuous" initial="calculated" declaredType="Power" derivative="56"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="30" dependencies="20 21 50"/>
    <Output valueReference="31" dependencies="20 21 50"/>
    <Output valueReference="32" dependencies="20 21 50"/>
    <Output valueReference="33" dependencies="20 21 50"/>
    <Output valueReference="34" dependencies="50"/>
    <Output valueReference="35" dependencies="20 21 50"/>
    <Output valueReference="36" dependencies="20"/>
    <Output valueReference="37" dependencies=""/>
    <Output valueReference="38" dependencies="21"/>
    <Output valueReference="39" dependencies="20 21 50"/>
    <Output valueReference="40" dependencies="20 21 50"/>
    <Output valueReference="41" dependencies="20 21 50"/>
    <Output valueReference="42" dependencies="20 21 50"/>
    <Output valueReference="50" dependencies="50"/>
    <Output valueReference="51" dependencies="51"/>
    <Output valueReference="52" dependencies="52"/>
    <Output valueReference="53" dependencies="53"/>
    <Output valueReference="54" dependencies="54"/>
    <Output valueReference="55" dependencies="55"/>
    <Output valueReference="56" dependencies="56"/>
    <ContinuousStateDerivative valueReference="80" dependencies="20 21 50"/>
    <ContinuousStateDerivative valueReference="81" dependencies="20 21 50"/>
    <ContinuousStateDerivative valueReference="82" dependencies="20 21 50"/>
    <ContinuousStateDerivative valueReference="83" dependencies="20 21 50"/>
    <ContinuousStateDerivative valueReference="84" dependencies="20 21 50"/>
    <ContinuousStateDerivative valueReference="85" dependencies="20 21 50"/>
    <ContinuousStateDerivative valueReference="86" dependencies="20 21 50"/>
    <InitialUnknown valueReference="30" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="31" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="32" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="33" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="34" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="35" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="36" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="37" dependencies="6 7"/>
    <InitialUnknown valueReference="38" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="39" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="40" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="41" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="42" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="50" dependencies="2"/>
    <InitialUnknown valueReference="51" dependencies=""/>
    <InitialUnknown valueReference="52" dependencies=""/>
    <InitialUnknown valueReference="53" dependencies=""/>
    <InitialUnknown valueReference="54" dependencies=""/>
    <InitialUnknown valueReference="55" dependencies=""/>
    <InitialUnknown valueReference="56" dependencies=""/>
    <InitialUnknown valueReference="80" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="81" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="82" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="83" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="84" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="85" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
    <InitialUnknown valueReference="86" dependencies="100 0 1 2 3 4 5 6 7 8 9 10 20 21"/>
  </ModelStructure>
</fmiModelDescription>
