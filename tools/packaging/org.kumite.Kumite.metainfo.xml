<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>org.kumite.Kumite</id>
  <metadata_license>CC0-1.0</metadata_license>
  <name>Kumite</name>
  <summary>Two-player martial-arts game with intelligent middle-level control</summary>
  <description>
    <p>
      In Kumite a player neither presses "punch" nor twists joints: click the opponent's head
      or chest to punch it (left button, left hand; right button, right hand) or drag your own
      hand to block, and an online optimizer finds the joint motions that do it, every frame,
      on a physically simulated upper-body fighter.
    </p>
    <p>
      Play against the AI at three levels, or over the internet: one player hosts, the other
      joins, and both computers step the same deterministic simulation.
    </p>
  </description>
  <launchable type="desktop-id">org.kumite.Kumite.desktop</launchable>
  <icon type="stock">kumite</icon>
  <categories>
    <category>Game</category>
    <category>ActionGame</category>
  </categories>
  <provides>
    <binary>kumite</binary>
  </provides>
  <supports>
    <control>pointing</control>
    <control>keyboard</control>
  </supports>
  <content_rating type="oars-1.1">
    <content_attribute id="violence-cartoon">mild</content_attribute>
    <content_attribute id="social-info">mild</content_attribute>
  </content_rating>
  <releases>
    <release version="@PROJECT_VERSION@" date="2026-12-15"/>
  </releases>
</component>
