<?xml version="1.0"?>
<OpenSimDocument Version="30000">
<ExternalLoads name="g">
<objects>
<PrescribedForce name="p"/>
</objects>
</ExternalLoads>
</OpenSimDocument>
