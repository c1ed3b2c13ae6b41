use rill::{World, SceneDef};
#[test]
fn cone_reopen() {
    let def: SceneDef = rill_scene::from_json(r#"{
        "fluid": {"spacing": 0.01},
        "containers": [{"shape": {"cone": {"top_width": 0.3, "bottom_width": 0.1, "height": 0.4, "opening": 0.03}}}]
    }"#).unwrap();
    let mut w = World::new(&def).unwrap();
    println!("outlets {}", w.containers()[0].outlets.len());
    w.set_outlet(0, 0, false, 0.03).unwrap();
    println!("closed; def outlets {:?}", w.def().containers[0].all_outlets());
    let r = w.set_outlet(0, 0, true, 0.03);
    println!("reopen: {:?}", r);
}
