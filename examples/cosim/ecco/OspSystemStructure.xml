<?xml version="1.0" encoding="UTF-8"?>
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>5e-05</BaseStepSize>
  <Algorithm>ecco</Algorithm>
  <Simulators>
    <Simulator name="vehicle" source="InfiniteBeamVehicle.fmu">
      <InitialValues>
        <InitialValue variable="kind"><Integer value="1"/></InitialValue>
        <InitialValue variable="ramp"><Real value="0.2"/></InitialValue>
        <InitialValue variable="h"><Real value="5e-05"/></InitialValue>
        <InitialValue variable="coupling"><Integer value="3"/></InitialValue>
        <InitialValue variable="m_w"><Real value="600.0"/></InitialValue>
        <InitialValue variable="M_b"><Real value="1300.0"/></InitialValue>
        <InitialValue variable="J_b"><Real value="1000.0"/></InitialValue>
        <InitialValue variable="half_wheelbase"><Real value="1.25"/></InitialValue>
        <InitialValue variable="k_1"><Real value="1200000.0"/></InitialValue>
        <InitialValue variable="c_1"><Real value="10000.0"/></InitialValue>
        <InitialValue variable="W_c"><Real value="98100.0"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="track" source="InfiniteBeamTrack.fmu">
      <InitialValues>
        <InitialValue variable="model"><Integer value="1"/></InitialValue>
        <InitialValue variable="E"><Real value="210000000000.0"/></InitialValue>
        <InitialValue variable="nu"><Real value="0.3"/></InitialValue>
        <InitialValue variable="I"><Real value="3.055e-05"/></InitialValue>
        <InitialValue variable="A"><Real value="0.007686"/></InitialValue>
        <InitialValue variable="rhoA"><Real value="60.34"/></InitialValue>
        <InitialValue variable="kappa"><Real value="0.8333333333333334"/></InitialValue>
        <InitialValue variable="length"><Real value="31.699999999999996"/></InitialValue>
        <InitialValue variable="element_size"><Real value="0.049999999999999996"/></InitialValue>
        <InitialValue variable="h"><Real value="5e-05"/></InitialValue>
        <InitialValue variable="speed"><Real value="40.0"/></InitialValue>
        <InitialValue variable="x0"><Real value="7.25"/></InitialValue>
        <InitialValue variable="n_contacts"><Integer value="2"/></InitialValue>
        <InitialValue variable="offset_1"><Real value="1.25"/></InitialValue>
        <InitialValue variable="offset_2"><Real value="-1.25"/></InitialValue>
        <InitialValue variable="k_H"><Real value="94000000000.0"/></InitialValue>
        <InitialValue variable="irregularity"><Integer value="1"/></InitialValue>
        <InitialValue variable="coupling"><Integer value="5"/></InitialValue>
        <InitialValue variable="support"><Integer value="2"/></InitialValue>
        <InitialValue variable="spacing"><Real value="0.6"/></InitialValue>
        <InitialValue variable="k_p"><Real value="120000000.0"/></InitialValue>
        <InitialValue variable="c_p"><Real value="25000.0"/></InitialValue>
        <InitialValue variable="m_s"><Real value="150.0"/></InitialValue>
        <InitialValue variable="k_b"><Real value="50000000.0"/></InitialValue>
        <InitialValue variable="c_b"><Real value="50000.0"/></InitialValue>
        <InitialValue variable="x_irregularity"><Real value="21.0"/></InitialValue>
        <InitialValue variable="angle"><Real value="0.01"/></InitialValue>
        <InitialValue variable="ramp_length"><Real value="1.0"/></InitialValue>
      </InitialValues>
    </Simulator>
  </Simulators>
  <Connections>
    <VariableConnection><Variable simulator="vehicle" name="z_1"/><Variable simulator="track" name="z_1"/></VariableConnection>
    <VariableConnection powerBond="contact_1"><Variable simulator="vehicle" name="v_1" causality="output"/><Variable simulator="track" name="v_1" causality="input"/></VariableConnection>
    <VariableConnection powerBond="contact_1"><Variable simulator="track" name="F_1" causality="output"/><Variable simulator="vehicle" name="F_1" causality="input"/></VariableConnection>
    <VariableConnection><Variable simulator="vehicle" name="z_2"/><Variable simulator="track" name="z_2"/></VariableConnection>
    <VariableConnection powerBond="contact_2"><Variable simulator="vehicle" name="v_2" causality="output"/><Variable simulator="track" name="v_2" causality="input"/></VariableConnection>
    <VariableConnection powerBond="contact_2"><Variable simulator="track" name="F_2" causality="output"/><Variable simulator="vehicle" name="F_2" causality="input"/></VariableConnection>
  </Connections>
  <EccoConfiguration>
    <SafetyFactor>0.8</SafetyFactor>
    <StepSize>5e-05</StepSize>
    <MinimumStepSize>5e-05</MinimumStepSize>
    <MaximumStepSize>0.0001</MaximumStepSize>
    <MinimumChangeRate>0.2</MinimumChangeRate>
    <MaximumChangeRate>1.5</MaximumChangeRate>
    <ProportionalGain>0.2</ProportionalGain>
    <IntegralGain>0.15</IntegralGain>
    <RelativeTolerance>0.0001</RelativeTolerance>
    <AbsoluteTolerance>0.0001</AbsoluteTolerance>
  </EccoConfiguration>
</OspSystemStructure>
