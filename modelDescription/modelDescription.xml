<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FlappingWing" guid="{13e7dd86-1bfd-81cd-32e0-28eec02a56c7}" description="Flapping-wing micro air vehicle (Madangopal, Khan, Agrawal 2005): crank-driven four-bar wings, rigid-link dynamics, DeLaurier strip aerodynamics, tension springs" version="0.1.0" license="MIT OR Apache-2.0" generationTool="flapping-wing 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="FlappingWing" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="FlappingWing" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/m">
      <BaseUnit m="-1" rad="1"/>
      <DisplayUnit name="deg/m" factor="57.29577951308232"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m2/s">
      <BaseUnit m="2" s="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
      <DisplayUnit name="g" factor="1000"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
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
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="prescribedSpeed" valueReference="200" description="true: crank turns at 2*pi*flappingFrequency from crankAngleStart and loadTorque is the required motor torque; false: crank driven by crankTorque" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="flappingFrequency" valueReference="0" description="Crank (flapping) frequency f of the prescribed-speed drive" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="2.2250738585072014e-308" max="1000" start="3.5"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="crankLength" valueReference="1" description="Crank length l1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="2.2250738585072014e-308" max="10" start="0.006"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="couplerLength" valueReference="2" description="Coupler length l2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="2.2250738585072014e-308" max="10" start="0.02"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="rockerLength" valueReference="3" description="Rocker length l3 (pivot C to joint B)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="2.2250738585072014e-308" max="10" start="0.015"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="wingLength" valueReference="4" description="Wing semi-span l4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="2.2250738585072014e-308" max="10" start="0.33"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="pivotX" valueReference="5" description="Lateral offset dx of the right rocker pivot C_R = (dx, dy)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10" max="10" start="0.015"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="pivotY" valueReference="6" description="Vertical offset dy of the rocker pivots" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10" max="10" start="0.01"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="crankMass" valueReference="7" description="Crank mass m1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="2.2250738585072014e-308" max="100" start="0.0005"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="couplerMass" valueReference="8" description="Coupler mass m2, each side" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="2.2250738585072014e-308" max="100" start="0.0005"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="rockerMass" valueReference="9" description="Rocker mass m3, each side" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="2.2250738585072014e-308" max="100" start="0.0005"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="wingMass" valueReference="10" description="Wing mass m4, each side" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="2.2250738585072014e-308" max="100" start="0.005"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="driveInertia" valueReference="11" description="Motor rotor and gearbox inertia reflected to the crank J_drive" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="100" start="0.0001"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="wingChord" valueReference="12" description="Wing chord c" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="2.2250738585072014e-308" max="10" start="0.16356"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="flightSpeed" valueReference="13" description="Flight speed U" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="2.2250738585072014e-308" max="100" start="5"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="airDensity" valueReference="14" description="Air density rho" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="0" max="10" start="1.225"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="flappingAxisAngle" valueReference="15" description="Pitch of the flapping axis to the stream theta_a" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948963" max="1.5707963267948963" start="0.06981317007977318"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="twistRate" valueReference="16" description="Feathering twist rate beta0: theta_d = -beta0*y*cos(crankAngle)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/m" displayUnit="deg/m" min="-1000" max="1000" start="0.9161826655663914"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="strips" valueReference="100" description="Number of aerodynamic strips per wing N" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="1000" start="20"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="suctionEfficiency" valueReference="17" description="Leading-edge suction efficiency eta_s" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.24652"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="springStiffness" valueReference="18" description="Spring stiffness ks (0: no springs)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="springFreeLength" valueReference="19" description="Spring free length l0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="2.2250738585072014e-308" max="10" start="0.04"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="springAttachment" valueReference="20" description="Spring attachment distance r along the wing from the pivot" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="10" start="0.04"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="torsionStiffness" valueReference="32" description="Torsion spring stiffness kt at each rocker pivot: torque -kt*(phi - phi0) on the wing (0: no torsion springs)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0" max="1000" start="0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="torsionNeutralRight" valueReference="33" description="Neutral flap angle phi0 of the right wing&apos;s torsion spring" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-3.1415926535897927" max="3.141592653589793" start="0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="torsionNeutralLeft" valueReference="34" description="Neutral flap angle phi0 of the left wing&apos;s torsion spring" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-3.1415926535897927" max="3.141592653589793" start="0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="crankAngleStart" valueReference="21" description="Crank angle at the start time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="crankSpeedStart" valueReference="22" description="Crank speed at the start time in the torque-driven mode (default 2*pi*f of the default parameters)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="rpm" min="-100000" max="100000" start="21.991148575128552"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="zeroLiftAngle" valueReference="23" description="Zero-lift angle alpha0 of the section (camber)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="meanPitch" valueReference="24" description="Mean pitch of the chord to the flapping axis theta_w" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="crossFlowDrag" valueReference="25" description="Post-stall cross-flow drag coefficient Cdcf" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="5" start="1.98"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="stallAngleMin" valueReference="26" description="Lower stall limit of the leading-edge angle of attack" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1000" max="1000" start="-0.22689280275926285"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="stallAngleMax" valueReference="27" description="Upper stall limit of the leading-edge angle of attack" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1000" max="1000" start="0.22689280275926285"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="separatedApparentMass" valueReference="28" description="Factor on the apparent-mass force in separated flow" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.5"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="gravity" valueReference="29" description="Gravitational acceleration g" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" max="100" start="9.81"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="kinematicViscosity" valueReference="30" description="Kinematic viscosity of air nu (skin-friction Reynolds number)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2/s" min="2.2250738585072014e-308" max="1" start="1.5e-5"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="frictionCoefficient" valueReference="31" description="Skin-friction drag coefficient Cdf, in [0, 1]; 0 (the start): computed as 0.89/(log10 Re)^2.58, Re = U*c/nu" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="crankTorque" valueReference="40" description="Motor torque applied to the crank (torque-driven mode; ignored when prescribedSpeed); start: the constant-speed mean load torque of the defaults" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0627"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="crankAngle" valueReference="50" description="Crank angle t1, continuous (not wrapped to one turn)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="crankSpeed" valueReference="51" description="Crank speed" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="crankAcceleration" valueReference="52" description="Crank acceleration" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="couplerAngleRight" valueReference="53" description="Right coupler angle t2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="rockerAngleRight" valueReference="54" description="Right rocker angle t3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="couplerAngleLeft" valueReference="55" description="Left coupler angle t4" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="rockerAngleLeft" valueReference="56" description="Left rocker angle t5" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="flapAngleRight" valueReference="57" description="Right flap angle phi_R (tip up positive)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="flapAngleLeft" valueReference="58" description="Left flap angle phi_L (tip up positive)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="lift" valueReference="59" description="Total lift of both wings" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="thrust" valueReference="60" description="Total thrust of both wings" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="liftRight" valueReference="61" description="Lift of the right wing" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="liftLeft" valueReference="62" description="Lift of the left wing" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="thrustRight" valueReference="63" description="Thrust of the right wing" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="thrustLeft" valueReference="64" description="Thrust of the left wing" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="aeroTorque" valueReference="65" description="Aerodynamic load torque at the crank" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="springTorque" valueReference="66" description="Load torque of the tension and torsion springs at the crank" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="inertiaTorque" valueReference="67" description="Inertia load torque at the crank (D + J_drive)*t1dd + C*t1d^2" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="gravityTorque" valueReference="68" description="Gravity load torque at the crank" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="loadTorque" valueReference="69" description="Total load torque the motor must supply at the crank (equals crankTorque when torque-driven)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="crankPower" valueReference="70" description="Power delivered at the crank, loadTorque*crankSpeed" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="aeroPower" valueReference="71" description="Power the flapping wings deliver to the air" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="kineticEnergy" valueReference="72" description="Kinetic energy of links and drive" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="potentialEnergy" valueReference="73" description="Gravity potential energy (zero at O) plus tension and torsion spring energy" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="crankWork" valueReference="74" description="Work done at the crank since the start, integral of crankTorque*crankSpeed (prescribed speed: loadTorque*crankSpeed)" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="aeroWork" valueReference="75" description="Work done on the air since the start, integral of aeroPower" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="der(crankAngle)" valueReference="80" description="Derivative of crankAngle: crankSpeed (prescribed speed: 2*pi*flappingFrequency)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="39"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="der(crankSpeed)" valueReference="81" description="Derivative of crankSpeed: crankAcceleration (prescribed speed: 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="40"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="der(crankWork)" valueReference="82" description="Derivative of crankWork: crankTorque*crankSpeed (prescribed speed: crankPower)" causality="local" variability="continuous" initial="calculated">
      <Real unit="W" derivative="63"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="der(aeroWork)" valueReference="83" description="Derivative of aeroWork: aeroPower" causality="local" variability="continuous" initial="calculated">
      <Real unit="W" derivative="64"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="39" dependencies="39"/>
      <Unknown index="40" dependencies="40"/>
      <Unknown index="41" dependencies="38 39 40"/>
      <Unknown index="42" dependencies="39"/>
      <Unknown index="43" dependencies="39"/>
      <Unknown index="44" dependencies="39"/>
      <Unknown index="45" dependencies="39"/>
      <Unknown index="46" dependencies="39"/>
      <Unknown index="47" dependencies="39"/>
      <Unknown index="48" dependencies="38 39 40"/>
      <Unknown index="49" dependencies="38 39 40"/>
      <Unknown index="50" dependencies="38 39 40"/>
      <Unknown index="51" dependencies="38 39 40"/>
      <Unknown index="52" dependencies="38 39 40"/>
      <Unknown index="53" dependencies="38 39 40"/>
      <Unknown index="54" dependencies="38 39 40"/>
      <Unknown index="55" dependencies="39"/>
      <Unknown index="56" dependencies="38 39 40"/>
      <Unknown index="57" dependencies="39"/>
      <Unknown index="58" dependencies="38 39 40"/>
      <Unknown index="59" dependencies="38 39 40"/>
      <Unknown index="60" dependencies="38 39 40"/>
      <Unknown index="61" dependencies="39 40"/>
      <Unknown index="62" dependencies="39"/>
      <Unknown index="63" dependencies="63"/>
      <Unknown index="64" dependencies="64"/>
    </Outputs>
    <Derivatives>
      <Unknown index="65" dependencies="40"/>
      <Unknown index="66" dependencies="38 39 40"/>
      <Unknown index="67" dependencies="38 39 40"/>
      <Unknown index="68" dependencies="38 39 40"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="39" dependencies="27"/>
      <Unknown index="40" dependencies="1 2 28"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="46" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="48" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="49" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="58" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="59" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="60" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="61" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="62" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="66" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="67" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="68" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
