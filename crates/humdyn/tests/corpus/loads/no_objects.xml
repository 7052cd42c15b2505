<?xml version="1.0"?>
<OpenSimDocument Version="30000">
<ExternalLoads name="g">
<datafile>x.mot</datafile>
</ExternalLoads>
</OpenSimDocument>
