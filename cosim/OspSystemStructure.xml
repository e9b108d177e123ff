<?xml version="1.0" encoding="utf-8"?>
<!-- The flapping-wing vehicle driven by the battery, DC motor and gearbox FMU, for libcosim
     (Open Simulation Platform). Schema: libcosim data/xsd/OspSystemStructure.xsd (version 0.1).
     Sources are relative to this file: build both FMUs first with the packaging crate
     (cosim/README.md gives the command; a double hyphen may not appear in an XML comment).
     Run: python cosim/libcosim_run.py (cosim/README.md). -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
    <StartTime>0.0</StartTime>
    <BaseStepSize>0.001</BaseStepSize>
    <Algorithm>fixedStep</Algorithm>
    <Simulators>
        <Simulator name="vehicle" source="../target/fmu/FlappingWing.fmu" stepSize="0.001">
            <InitialValues>
                <!-- from rest -->
                <InitialValue variable="crankSpeedStart">
                    <Real value="0.0"/>
                </InitialValue>
                <!-- the motor's rotor inertia reflected to the crank, N^2 J_rotor = 45^2 x 0.53e-7 -->
                <InitialValue variable="driveInertia">
                    <Real value="1.07325e-4"/>
                </InitialValue>
            </InitialValues>
        </Simulator>
        <Simulator name="motor" source="../target/fmu/DcMotorDrive.fmu" stepSize="0.001">
            <InitialValues>
                <!-- 22 rad/s (3.5 Hz) at the constant-speed mean load on a fresh battery -->
                <InitialValue variable="throttle">
                    <Real value="0.843"/>
                </InitialValue>
            </InitialValues>
        </Simulator>
    </Simulators>
    <Connections>
        <VariableConnection>
            <Variable simulator="motor" name="crankTorque"/>
            <Variable simulator="vehicle" name="crankTorque"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vehicle" name="crankSpeed"/>
            <Variable simulator="motor" name="crankSpeed"/>
        </VariableConnection>
    </Connections>
</OspSystemStructure>
