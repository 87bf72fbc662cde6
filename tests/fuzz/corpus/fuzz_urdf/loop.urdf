<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
 <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
 <joint name="j2" type="continuous"><parent link="b"/><child link="c"/><axis xyz="1 0 0"/></joint>
 <joint name="j3" type="prismatic"><parent link="c"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>
