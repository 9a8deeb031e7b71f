<!-- mpl's file, not Meta-World's: Meta-World's drawer as one loadable model. Meta-World's own
     assets/objects/drawer.xml includes the same two pieces, unchanged, and also its table scene
     (basic_scene.xml: a table, walls, lights and a floor plane), which is left out here. meshdir
     makes the dependencies' "../objects/meshes/drawer/..." paths resolve as they do from
     assets/objects/. The object's root frame is the world frame of this file. -->
<mujoco model="metaworld_drawer">
  <compiler meshdir="../assets/objects"/>
  <include file="../assets/objects/assets/drawer_dependencies.xml"/>
  <worldbody>
    <include file="../assets/objects/assets/drawer.xml"/>
  </worldbody>
</mujoco>
