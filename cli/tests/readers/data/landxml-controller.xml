<?xml version="1.0" encoding="UTF-8"?>
<!-- A survey controller's export, written by hand for the reader tests: topography
     points as CgPoints ("northing easting elevation"), and a surface of source data
     only (an outer boundary, a pond, two breaklines), no triangles. -->
<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:schemaLocation="http://www.landxml.org/schema/LandXML-1.2 http://www.landxml.org/schema/LandXML-1.2/LandXML-1.2.xsd" version="1.2" date="2024-05-14" time="09:12:00" language="English" readOnly="false">
  <Units>
    <Metric areaUnit="squareMeter" linearUnit="meter" volumeUnit="cubicMeter" temperatureUnit="celsius" pressureUnit="milliBars" angularUnit="decimal degrees" directionUnit="decimal degrees"/>
  </Units>
  <CoordinateSystem name="ETRS89 / UTM zone 32N" epsgCode="25832" horizontalDatum="ETRS89" verticalDatum="DHHN2016"/>
  <Project name="Baugrube Nord" desc="Topo survey"/>
  <Application name="Field controller" manufacturer="Example Instruments" version="5.1.2" timeStamp="2024-05-14T09:12:00">
    <Author createdBy="surveyor" createdByEmail="survey@example.com"/>
  </Application>
  <CgPoints name="Topo">
    <CgPoint name="1" code="GND" oID="a1">5800010.000 500010.000 101.50</CgPoint>
    <CgPoint name="2" code="GND" oID="a2">5800012.000 500030.000 102.10</CgPoint>
    <CgPoint name="3" code="GND" oID="a3">5800008.000 500055.000 102.80</CgPoint>
    <CgPoint name="4" code="GND" oID="a4">5800015.000 500080.000 103.00</CgPoint>
    <CgPoint name="5" code="GND" oID="a5">5800040.000 500092.000 103.60</CgPoint>
    <CgPoint name="6" code="GND" oID="a6">5800035.000 500070.000 102.90</CgPoint>
    <CgPoint name="7" code="GND" oID="a7">5800030.000 500045.000 102.20</CgPoint>
    <CgPoint name="8" code="GND" oID="a8">5800035.000 500020.000 101.70</CgPoint>
    <CgPoint name="9" code="GND" oID="a9">5800060.000 500008.000 101.90</CgPoint>
    <CgPoint name="10" code="GND" oID="a10">5800062.000 500035.000 102.60</CgPoint>
    <CgPoint name="11" code="GND" oID="a11">5800065.000 500060.000 103.10</CgPoint>
    <CgPoint name="12" code="GND" oID="a12">5800070.000 500085.000 103.90</CgPoint>
    <CgPoint name="13" code="GND" oID="a13">5800050.000 500050.000 102.50</CgPoint>
    <CgPoint name="14" code="GND" oID="a14">5800050.000 500025.000 101.80</CgPoint>
    <CgPoint name="15" code="GND" oID="a15">5800052.000 500075.000 103.30</CgPoint>
    <!-- A check shot on point 5, stored by reference. -->
    <CgPoint name="16" code="CHK" pntRef="5"/>
    <CgPoint name="100" code="CORNER">5800000.000 500000.000 101.20</CgPoint>
    <CgPoint name="101" code="CORNER">5800000.000 500100.000 103.40</CgPoint>
    <CgPoint name="102" code="CORNER">5800080.000 500100.000 104.10</CgPoint>
    <CgPoint name="103" code="CORNER">5800080.000 500000.000 102.00</CgPoint>
  </CgPoints>
  <Surfaces>
    <Surface name="Topo surface" desc="existing ground">
      <SourceData>
        <Boundaries>
          <Boundary name="site" bndType="outer" edgeTrim="true">
            <PntList3D>5800000.000 500000.000 101.20 5800000.000 500100.000 103.40
              5800080.000 500100.000 104.10 5800080.000 500000.000 102.00
              5800000.000 500000.000 101.20</PntList3D>
          </Boundary>
          <Boundary name="pond" bndType="void" edgeTrim="true">
            <PntList2D>5800038.000 500040.000 5800036.000 500052.000 5800044.000 500058.000 5800047.000 500050.000 5800045.000 500042.000</PntList2D>
          </Boundary>
        </Boundaries>
        <Breaklines>
          <Breakline name="ditch" brkType="standard">
            <PntList3D>5800025.000 500005.000 101.00 5800022.000 500040.000 101.40 5800028.000 500095.000 102.00</PntList3D>
          </Breakline>
          <Breakline name="kerb" brkType="standard">
            <PntList3D>5800072.000 500015.000 101.60 5800076.000 500090.000 103.50</PntList3D>
          </Breakline>
        </Breaklines>
      </SourceData>
    </Surface>
  </Surfaces>
</LandXML>
