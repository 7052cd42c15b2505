<?xml version="1.0"?>
<OpenSimDocument Version="30000">
<ExternalLoads name="g">
<objects>
<ExternalForce name="right"><force_identifier>ground_force_v</force_identifier></ExternalForce>
</objects>
</ExternalLoads>
</OpenSimDocument>
