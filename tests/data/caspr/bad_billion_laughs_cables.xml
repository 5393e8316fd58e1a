<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE cables [
  <!ENTITY lol "lol">
  <!ENTITY lol1 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
  <!ENTITY lol2 "&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;">
  <!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">
  <!ENTITY lol4 "&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;">
  <!ENTITY lol5 "&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;">
  <!ENTITY lol6 "&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;">
  <!ENTITY lol7 "&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;">
  <!ENTITY lol8 "&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;">
  <!ENTITY lol9 "&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;">
]>
<cables default_cable_set="main">
  <cable_set id="main">
    <cable_ideal name="cable 1" attachment_reference="com">
      <properties>
        <force_min>1.0</force_min>
        <force_max>&lol9;</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>0.0 0.0 1.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>-0.1 -0.1 0.05</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 2" attachment_reference="com">
      <properties>
        <force_min>1.0</force_min>
        <force_max>200.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>1.0 0.0 1.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.1 -0.1 0.05</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 3" attachment_reference="com">
      <properties>
        <force_min>1.0</force_min>
        <force_max>200.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>1.0 1.0 1.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.1 0.1 0.05</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 4" attachment_reference="com">
      <properties>
        <force_min>1.0</force_min>
        <force_max>200.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>0.0 1.0 1.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>-0.1 0.1 0.05</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 5" attachment_reference="com">
      <properties>
        <force_min>1.0</force_min>
        <force_max>200.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>0.0 0.0 0.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>-0.1 -0.1 -0.05</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 6" attachment_reference="com">
      <properties>
        <force_min>1.0</force_min>
        <force_max>200.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>1.0 0.0 0.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.1 -0.1 -0.05</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 7" attachment_reference="joint">
      <properties>
        <force_min>1.0</force_min>
        <force_max>200.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>1.0 1.0 0.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.2 0.1 0.0</location>
        </attachment>
      </attachments>
    </cable_ideal>
    <cable_ideal name="cable 8" attachment_reference="joint">
      <properties>
        <force_min>1.0</force_min>
        <force_max>200.0</force_max>
      </properties>
      <attachments>
        <attachment>
          <link>0</link>
          <location>0.0 1.0 0.0</location>
        </attachment>
        <attachment>
          <link>1</link>
          <location>0.0 0.1 0.0</location>
        </attachment>
      </attachments>
    </cable_ideal>
  </cable_set>
</cables>
