<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="l" default="2"/>
  <xacro:arg name="flag" default="false"/>
  <xacro:property name="pi" value="3.14"/>
  <xacro:property name="half" value="$(eval l * 0.5)"/>
  <xacro:property name="twice" value="${xacro.arg('l') * 2}"/>
  <xacro:property name="sides" value="${['left', 'right']}"/>
  <xacro:macro name="leg" params="side *origin reflect:=1">
    <link name="${side}_leg"><xacro:insert_block name="origin"/></link>
  </xacro:macro>
  <xacro:leg side="${sides[0]}"><origin xyz="0 ${reflect if False else 1} 0"/></xacro:leg>
  <xacro:unless value="$(arg flag)"><link name="a${half}_${twice}_${pi}_${radians(180)}"/></xacro:unless>
  <xacro:if value="${half > 0.9 and not False}"><link name="b${-pi/2}"/></xacro:if>
</robot>
