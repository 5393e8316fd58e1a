<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE cables SYSTEM "../../../templates/cables.dtd">
<cables default_cable_set="3_cables">
  <cable_set id="3_cables">
    <cable_ideal name="cable 1" attachment_reference="com">
      <properties>
        <force_min>0.001</force_min>
        <force_max>100.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>0.0 0.0 0.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.0 0.0 0.0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 2" attachment_reference="com">
      <properties>
        <force_min>0.001</force_min>
        <force_max>100.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>1.0 0.0 2.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.0 0.0 0.0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 3" attachment_reference="com">
      <properties>
        <force_min>0.001</force_min>
        <force_max>100.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>2.0 0.0 0.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.0 0.0 0.0</location>
        </attachment>
      </attachments>
    </cable_ideal>
  </cable_set>
  <cable_set id="4_cables">
    <cable_ideal name="cable 1" attachment_reference="com">
      <properties>
        <force_min>5.0</force_min>
        <force_max>50.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>0.5 0.0 0.5</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.0 0.0 0.0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 2" attachment_reference="com">
      <properties>
        <force_min>5.0</force_min>
        <force_max>50.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>-0.5 0.0 0.5</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.0 0.0 0.0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 3" attachment_reference="com">
      <properties>
        <force_min>5.0</force_min>
        <force_max>50.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>-0.5 0.0 -0.5</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.0 0.0 0.0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 4" attachment_reference="com">
      <properties>
        <force_min>5.0</force_min>
        <force_max>50.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>0.5 0.0 -0.5</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.0 0.0 0.0</location>
        </attachment>
      </attachments>
    </cable_ideal>
  </cable_set>
</cables>
