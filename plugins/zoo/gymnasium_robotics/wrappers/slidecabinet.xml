<!-- mpl's file, not gymnasium-robotics': Franka Kitchen's the slide cabinet (its sliding door: joint slide_cabinet) as one loadable
     model. The kitchen's item files are <mujocoinclude> pieces that its kitchen_env_model.xml includes;
     this includes the same two, unchanged, as that file does (its compiler's angle and texture folder;
     meshdir such that the asset file's "../../kitchen_assets/meshes/..." paths resolve), without the
     rest of the kitchen. The object's root frame is the world frame of this file. -->
<mujoco model="kitchen_slidecabinet">
  <compiler angle="radian" meshdir="../envs/assets/kitchen_franka/kitchen_assets/item_assets" texturedir="../envs/assets/kitchen_franka/kitchen_assets/textures"/>
  <include file="../envs/assets/kitchen_franka/kitchen_assets/item_assets/slidecabinet_asset.xml"/>
  <worldbody>
    <include file="../envs/assets/kitchen_franka/kitchen_assets/item_assets/slidecabinet_chain.xml"/>
  </worldbody>
</mujoco>
