<?xml version="1.0" encoding="utf-8"?>
<!--
  GenICam description of phenorig's simulated GigE Vision camera.

  It describes the register map of Aravis's ArvFakeCamera (the addresses are that device's), with
  one difference that makes a simulated hardware trigger line possible: the TriggerSource entry
  "Line0" carries the register value that the fake camera treats as its software source. The
  host configures the camera exactly as the real rig's (TriggerMode On, TriggerSource Line0,
  TriggerActivation RisingEdge), and rig-sim writes the TriggerSoftware register whenever the
  turntable firmware raises its trigger output: for the host, a hardware-triggered camera.
-->
<RegisterDescription
	ModelName="PhenorigSim"
	VendorName="phenorig"
	StandardNameSpace="None"
	SchemaMajorVersion="1"
	SchemaMinorVersion="0"
	SchemaSubMinorVersion="1"
	MajorVersion="1"
	MinorVersion="0"
	SubMinorVersion="0"
	ToolTip="phenorig simulated rig camera"
	ProductGuid="0"
	VersionGuid="0"
	xmlns="http://www.genicam.org/GenApi/Version_1_0"
	xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
	xsi:schemaLocation="http://www.genicam.org/GenApi/Version_1_0 GenApiSchema.xsd">

	<Category Name="Root" NameSpace="Standard">
		<pFeature>DeviceControl</pFeature>
		<pFeature>ImageFormatControl</pFeature>
		<pFeature>AcquisitionControl</pFeature>
		<pFeature>AnalogControl</pFeature>
		<pFeature>TransportLayerControl</pFeature>
	</Category>

	<!-- Device identity: strings in the GigE Vision bootstrap registers. -->
	<Category Name="DeviceControl" NameSpace="Standard">
		<pFeature>DeviceVendorName</pFeature>
		<pFeature>DeviceModelName</pFeature>
		<pFeature>DeviceVersion</pFeature>
		<pFeature>DeviceSerialNumber</pFeature>
	</Category>
	<StringReg Name="DeviceVendorName" NameSpace="Standard">
		<Address>0x48</Address><Length>32</Length><AccessMode>RO</AccessMode><pPort>Device</pPort>
	</StringReg>
	<StringReg Name="DeviceModelName" NameSpace="Standard">
		<Address>0x68</Address><Length>32</Length><AccessMode>RO</AccessMode><pPort>Device</pPort>
	</StringReg>
	<StringReg Name="DeviceVersion" NameSpace="Standard">
		<Address>0x88</Address><Length>32</Length><AccessMode>RO</AccessMode><pPort>Device</pPort>
	</StringReg>
	<StringReg Name="DeviceSerialNumber" NameSpace="Standard">
		<Address>0xd8</Address><Length>16</Length><AccessMode>RO</AccessMode><pPort>Device</pPort>
	</StringReg>

	<!-- Image format -->
	<Category Name="ImageFormatControl" NameSpace="Standard">
		<pFeature>SensorWidth</pFeature>
		<pFeature>SensorHeight</pFeature>
		<pFeature>OffsetX</pFeature>
		<pFeature>OffsetY</pFeature>
		<pFeature>Width</pFeature>
		<pFeature>Height</pFeature>
		<pFeature>PixelFormat</pFeature>
	</Category>
	<IntReg Name="SensorWidthReg" NameSpace="Custom">
		<Address>0x11c</Address><Length>4</Length><AccessMode>RO</AccessMode><pPort>Device</pPort>
		<Sign>Unsigned</Sign><Endianess>BigEndian</Endianess>
	</IntReg>
	<Integer Name="SensorWidth" NameSpace="Standard"><pValue>SensorWidthReg</pValue></Integer>
	<IntReg Name="SensorHeightReg" NameSpace="Custom">
		<Address>0x118</Address><Length>4</Length><AccessMode>RO</AccessMode><pPort>Device</pPort>
		<Sign>Unsigned</Sign><Endianess>BigEndian</Endianess>
	</IntReg>
	<Integer Name="SensorHeight" NameSpace="Standard"><pValue>SensorHeightReg</pValue></Integer>
	<IntReg Name="OffsetXReg" NameSpace="Custom">
		<Address>0x130</Address><Length>4</Length><AccessMode>RW</AccessMode><pPort>Device</pPort>
		<Sign>Unsigned</Sign><Endianess>BigEndian</Endianess>
	</IntReg>
	<Integer Name="OffsetX" NameSpace="Standard">
		<pValue>OffsetXReg</pValue><Min>0</Min><pMax>SensorWidth</pMax><Inc>1</Inc>
	</Integer>
	<IntReg Name="OffsetYReg" NameSpace="Custom">
		<Address>0x134</Address><Length>4</Length><AccessMode>RW</AccessMode><pPort>Device</pPort>
		<Sign>Unsigned</Sign><Endianess>BigEndian</Endianess>
	</IntReg>
	<Integer Name="OffsetY" NameSpace="Standard">
		<pValue>OffsetYReg</pValue><Min>0</Min><pMax>SensorHeight</pMax><Inc>1</Inc>
	</Integer>
	<IntReg Name="WidthReg" NameSpace="Custom">
		<Address>0x100</Address><Length>4</Length><AccessMode>RW</AccessMode><pPort>Device</pPort>
		<Sign>Unsigned</Sign><Endianess>BigEndian</Endianess>
	</IntReg>
	<Integer Name="Width" NameSpace="Standard">
		<pValue>WidthReg</pValue><Min>16</Min><pMax>SensorWidth</pMax><Inc>1</Inc>
	</Integer>
	<IntReg Name="HeightReg" NameSpace="Custom">
		<Address>0x104</Address><Length>4</Length><AccessMode>RW</AccessMode><pPort>Device</pPort>
		<Sign>Unsigned</Sign><Endianess>BigEndian</Endianess>
	</IntReg>
	<Integer Name="Height" NameSpace="Standard">
		<pValue>HeightReg</pValue><Min>16</Min><pMax>SensorHeight</pMax><Inc>1</Inc>
	</Integer>
	<!-- PFNC codes: Mono8 0x01080001, RGB8 0x02180014, BayerRG8 0x01080009. -->
	<Enumeration Name="PixelFormat" NameSpace="Standard">
		<EnumEntry Name="Mono8" NameSpace="Standard"><Value>17301505</Value></EnumEntry>
		<EnumEntry Name="RGB8" NameSpace="Standard"><Value>35127316</Value></EnumEntry>
		<EnumEntry Name="BayerRG8" NameSpace="Standard"><Value>17301513</Value></EnumEntry>
		<pValue>PixelFormatReg</pValue>
	</Enumeration>
	<IntReg Name="PixelFormatReg" NameSpace="Custom">
		<Address>0x128</Address><Length>4</Length><AccessMode>RW</AccessMode><pPort>Device</pPort>
		<Sign>Unsigned</Sign><Endianess>BigEndian</Endianess>
	</IntReg>

	<!-- Acquisition and triggers -->
	<Category Name="AcquisitionControl" NameSpace="Standard">
		<pFeature>AcquisitionMode</pFeature>
		<pFeature>AcquisitionStart</pFeature>
		<pFeature>AcquisitionStop</pFeature>
		<pFeature>TriggerSelector</pFeature>
		<pFeature>TriggerMode</pFeature>
		<pFeature>TriggerSource</pFeature>
		<pFeature>TriggerActivation</pFeature>
		<pFeature>TriggerSoftware</pFeature>
		<pFeature>ExposureTimeAbs</pFeature>
	</Category>
	<IntReg Name="AcquisitionReg" NameSpace="Custom">
		<Address>0x124</Address><Length>4</Length><AccessMode>WO</AccessMode><pPort>Device</pPort>
		<Sign>Unsigned</Sign><Endianess>BigEndian</Endianess>
	</IntReg>
	<Command Name="AcquisitionStart" NameSpace="Standard"><pValue>AcquisitionReg</pValue><CommandValue>1</CommandValue></Command>
	<Command Name="AcquisitionStop" NameSpace="Standard"><pValue>AcquisitionReg</pValue><CommandValue>0</CommandValue></Command>
	<Enumeration Name="AcquisitionMode" NameSpace="Standard">
		<EnumEntry Name="Continuous" NameSpace="Standard"><Value>1</Value></EnumEntry>
		<pValue>AcquisitionModeReg</pValue>
	</Enumeration>
	<IntReg Name="AcquisitionModeReg" NameSpace="Custom">
		<Address>0x12c</Address><Length>4</Length><AccessMode>RW</AccessMode><pPort>Device</pPort>
		<Sign>Unsigned</Sign><Endianess>BigEndian</Endianess>
	</IntReg>
	<!-- One selector, FrameStart: the registers below are its bank (offset 0 of 0x20 per selector). -->
	<Enumeration Name="TriggerSelector" NameSpace="Standard">
		<EnumEntry Name="FrameStart" NameSpace="Standard"><Value>0</Value></EnumEntry>
		<pValue>TriggerSelectorValue</pValue>
	</Enumeration>
	<Integer Name="TriggerSelectorValue" NameSpace="Custom"><Value>0</Value><Min>0</Min><Max>0</Max></Integer>
	<Enumeration Name="TriggerMode" NameSpace="Standard">
		<EnumEntry Name="Off" NameSpace="Standard"><Value>0</Value></EnumEntry>
		<EnumEntry Name="On" NameSpace="Standard"><Value>1</Value></EnumEntry>
		<pValue>TriggerModeReg</pValue>
	</Enumeration>
	<IntReg Name="TriggerModeReg" NameSpace="Custom">
		<Address>0x300</Address><Length>4</Length><AccessMode>RW</AccessMode><pPort>Device</pPort>
		<Sign>Unsigned</Sign><Endianess>BigEndian</Endianess>
	</IntReg>
	<!-- Line0 is the simulated hardware line: the value the fake camera takes as software.
	     Line1 is an input with nothing wired to it (and the register's value at power-up). -->
	<Enumeration Name="TriggerSource" NameSpace="Standard">
		<EnumEntry Name="Line0" NameSpace="Standard"><Value>1</Value></EnumEntry>
		<EnumEntry Name="Line1" NameSpace="Standard"><Value>0</Value></EnumEntry>
		<pValue>TriggerSourceReg</pValue>
	</Enumeration>
	<IntReg Name="TriggerSourceReg" NameSpace="Custom">
		<Address>0x304</Address><Length>4</Length><AccessMode>RW</AccessMode><pPort>Device</pPort>
		<Sign>Unsigned</Sign><Endianess>BigEndian</Endianess>
	</IntReg>
	<Enumeration Name="TriggerActivation" NameSpace="Standard">
		<EnumEntry Name="RisingEdge" NameSpace="Standard"><Value>0</Value></EnumEntry>
		<pValue>TriggerActivationReg</pValue>
	</Enumeration>
	<IntReg Name="TriggerActivationReg" NameSpace="Custom">
		<Address>0x308</Address><Length>4</Length><AccessMode>RW</AccessMode><pPort>Device</pPort>
		<Sign>Unsigned</Sign><Endianess>BigEndian</Endianess>
	</IntReg>
	<!-- Kept for tools that probe it; with the source on Line0 only rig-sim's pulses expose. -->
	<Command Name="TriggerSoftware" NameSpace="Standard"><pValue>TriggerSoftwareReg</pValue><CommandValue>1</CommandValue></Command>
	<IntReg Name="TriggerSoftwareReg" NameSpace="Custom">
		<Address>0x30c</Address><Length>4</Length><AccessMode>WO</AccessMode><pPort>Device</pPort>
		<Sign>Unsigned</Sign><Endianess>BigEndian</Endianess>
	</IntReg>
	<IntReg Name="ExposureTimeReg" NameSpace="Custom">
		<Address>0x120</Address><Length>4</Length><AccessMode>RW</AccessMode><pPort>Device</pPort>
		<Sign>Unsigned</Sign><Endianess>BigEndian</Endianess>
	</IntReg>
	<Float Name="ExposureTimeAbs" NameSpace="Standard">
		<pValue>ExposureTimeConverter</pValue><Min>10</Min><Max>10000000</Max><Unit>us</Unit>
	</Float>
	<Converter Name="ExposureTimeConverter" NameSpace="Custom">
		<FormulaTo>FROM</FormulaTo><FormulaFrom>TO</FormulaFrom><pValue>ExposureTimeReg</pValue>
	</Converter>

	<Category Name="AnalogControl" NameSpace="Standard"><pFeature>GainRaw</pFeature></Category>
	<IntReg Name="GainRawReg" NameSpace="Custom">
		<Address>0x110</Address><Length>4</Length><AccessMode>RW</AccessMode><pPort>Device</pPort>
		<Sign>Unsigned</Sign><Endianess>BigEndian</Endianess>
	</IntReg>
	<Integer Name="GainRaw" NameSpace="Standard"><pValue>GainRawReg</pValue><Min>0</Min><Max>10</Max></Integer>

	<!-- Transport layer -->
	<Category Name="TransportLayerControl" NameSpace="Standard">
		<pFeature>PayloadSize</pFeature>
		<pFeature>TLParamsLocked</pFeature>
	</Category>
	<IntSwissKnife Name="PayloadSize" NameSpace="Standard">
		<pVariable Name="W">Width</pVariable>
		<pVariable Name="H">Height</pVariable>
		<pVariable Name="F">PixelFormatReg</pVariable>
		<!-- Bits per pixel sit in bits 16-23 of a PFNC code. -->
		<Formula>W * H * ((F &gt;&gt; 16) &amp; 0xFF) / 8</Formula>
	</IntSwissKnife>
	<Integer Name="TLParamsLocked" NameSpace="Standard"><Value>0</Value><Min>0</Min><Max>1</Max></Integer>

	<Port Name="Device" NameSpace="Standard"/>
</RegisterDescription>
